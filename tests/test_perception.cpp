// SPDX-License-Identifier: BSD-3-Clause
// The RGB-D tracker, the renderer and their files: from pixels to goals.
#include <hifes/infer/observe.hpp>
#include <hifes/perception/demo_render.hpp>
#include <hifes/perception/frame_dir.hpp>
#include <hifes/perception/picture.hpp>
#include <hifes/sim/paper_tasks.hpp>

#include "catch.hpp"
#include "helpers.hpp"
#include "mini_xml.hpp"
#include "render_helpers.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

using namespace hifes::perception;

std::string parse_error_of(void (*f)(const std::string&), const std::string& text) {
  try {
    f(text);
  } catch (const hifes::InvalidArgument& e) {
    return e.what();
  }
  return "";
}

/// A flat grey floor 1 m in front of a camera looking straight down the world's -z (camera at
/// z = 1), with coloured square patches: each (u0, v0, size, colour, depth).
struct Patch {
  int u0, v0, size;
  Rgb color;
  float depth;
};
RgbdFrame synthetic(const std::vector<Patch>& patches, int w = 160, int h = 120) {
  RgbdFrame f;
  f.camera.intrinsics = Intrinsics::from_fov(w, h, 1.0);
  // optical z along world -z, x along world x, y along world -y
  f.camera.world_T_camera.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  f.camera.world_T_camera.translation() = Eigen::Vector3d(0, 0, 1);
  f.color = ColorImage(w, h, Rgb{128, 128, 128});
  f.depth = DepthImage(w, h, 1.0f);
  for (const auto& p : patches)
    for (int v = p.v0; v < p.v0 + p.size; ++v)
      for (int u = p.u0; u < p.u0 + p.size; ++u) f.color.at(u, v) = p.color, f.depth.at(u, v) = p.depth;
  return f;
}

ObjectModel green_model() {
  ObjectModel m;
  m.name = "dish-green";
  m.color = HsvRange{110, 150, 0.5, 1, 0.2, 1};
  m.size.min_points = 20;
  m.size.max_extent = 0.2;
  return m;
}

constexpr Rgb green{40, 170, 60};
constexpr Rgb grey{128, 128, 128};

}  // namespace

TEST_CASE("Aero's head camera chain gives arm_chain.md's camera pose at zero", "[perception][aero]") {
  const auto c = hifes::aero_head_camera<double>();
  REQUIRE(c.dof() == 3);
  const auto T = c.forward(Eigen::VectorXd::Zero(3));
  CHECK((T.translation() - Eigen::Vector3d(0, 0.035, 0.548)).norm() < 1e-6);
  const Eigen::Quaterniond q(T.linear()), want(0.461130, -0.536059, 0.536059, -0.461130);
  CHECK(std::abs(q.dot(want)) > 1 - 1e-6);
}

TEST_CASE("PPM and 16-bit PGM round trip, depth in millimetres", "[perception][io]") {
  ColorImage c(7, 5);
  DepthImage d(7, 5);
  for (std::size_t i = 0; i < c.size(); ++i) {
    c.data[i] = Rgb{static_cast<std::uint8_t>(i * 7), static_cast<std::uint8_t>(255 - i),
                    static_cast<std::uint8_t>(i * 3)};
    d.data[i] = static_cast<float>(i) * 0.123f;
  }
  const auto c2 = parse_ppm(format_ppm(c));
  REQUIRE(c2.width == 7);
  REQUIRE(c2.height == 5);
  CHECK(c2.data == c.data);
  const auto d2 = parse_depth_pgm(format_depth_pgm(d));
  for (std::size_t i = 0; i < d.size(); ++i) CHECK(std::abs(d2.data[i] - d.data[i]) <= 0.0005f);
  const char raw[] = "P5\n# a comment\n2 1\n65535\n\x01\x02\x00\x00";
  CHECK(parse_depth_pgm(std::string(raw, sizeof raw - 1)).data[0] == Approx(0.258).margin(1e-6));
  CHECK_THROWS_WITH(format_depth_pgm(DepthImage(1, 1, 70.0f)),
                    Catch::Contains("cannot be written in millimetres"));
}

TEST_CASE("an image file over max_image_pixels is a LimitError from its header, before its raster is read",
          "[perception][io][limits]") {
  const std::string dir = std::string(HIFES_TEST_TMP) + "/huge_image";
  std::filesystem::create_directories(dir);
  // The header says 4096 x 4096 (2^24 pixels, twice the limit); the file holds no raster, so a
  // reader that read it whole first would report the truncation instead.
  std::ofstream(dir + "/big.ppm", std::ios::binary) << "P6\n4096 4096\n255\n";
  std::ofstream(dir + "/big.pgm", std::ios::binary) << "P5\n4096 4096\n65535\n";
  CHECK_THROWS_AS(read_ppm(dir + "/big.ppm"), hifes::LimitError);
  CHECK_THROWS_WITH(
      read_ppm(dir + "/big.ppm"),
      Catch::Contains("big.ppm:1:17: expected an image of at most 8388608 pixels, found 4096 x 4096"));
  CHECK_THROWS_AS(read_depth_pgm(dir + "/big.pgm"), hifes::LimitError);
  // The largest side that fits, whole: read.
  std::ofstream(dir + "/fits.pgm", std::ios::binary) << "P5\n2896 2896\n255\n"
                                                     << std::string(2896u * 2896u, '\x01');
  CHECK(read_depth_pgm(dir + "/fits.pgm").size() == 2896u * 2896u);
  // A header longer than the first KiB (a long comment) is still read whole.
  std::ofstream(dir + "/comment.pgm", std::ios::binary) << "P5\n#" << std::string(2000, 'c') << "\n2 1\n255\n"
                                                        << std::string(2, '\x02');
  CHECK(read_depth_pgm(dir + "/comment.pgm").data[1] == Approx(0.002).margin(1e-6));
}

TEST_CASE("malformed image files are refused with where and what", "[perception][io][errors]") {
  const auto ppm = [](const std::string& t) { (void)parse_ppm(t, "x.ppm"); };
  const auto pgm = [](const std::string& t) { (void)parse_depth_pgm(t, "x.pgm"); };
  CHECK_THAT(parse_error_of(ppm, "P3\n1 1\n255\n"), Catch::Contains("x.ppm:1:1: not a binary PPM (P6)"));
  CHECK_THAT(parse_error_of(ppm, "P6\n2 2\n255\nabc"),
             Catch::Contains("the raster is truncated: 3 bytes for 12"));
  CHECK_THAT(parse_error_of(ppm, "P6\n100000 100000\n255\n"),
             Catch::Contains("expected an image of at most 8388608 pixels, found 100000 x 100000"));
  CHECK_THAT(parse_error_of(ppm, "P6\n0 4\n255\n"), Catch::Contains("is empty"));
  CHECK_THAT(parse_error_of(ppm, "P6\n1 1\n65535\n"), Catch::Contains("maxval <= 255"));
  CHECK_THAT(parse_error_of(ppm, "P6\nx"), Catch::Contains("expected the width"));
  CHECK_THAT(parse_error_of(ppm, "P6\n1 1\n255"), Catch::Contains("one whitespace byte after maxval"));
  CHECK_THAT(parse_error_of(pgm, "P5\n1 1\n1000\n\x03\xe9"),
             Catch::Contains("sample 1001 is above maxval 1000"));
  CHECK_THAT(parse_error_of(pgm, "P5\n1 1\n0\n"), Catch::Contains("maxval must be in 1..65535"));
  CHECK_THAT(parse_error_of(pgm, "P5\n1 1\n99999999\n"), Catch::Contains("maxval is larger than 65535"));
  CHECK_THROWS_WITH(read_ppm("/nonexistent/x.ppm"), Catch::Contains("/nonexistent/x.ppm: cannot open"));
  CHECK_THAT(parse_error_of(ppm, "P6\n1 1\n255\nabcd"),
             Catch::Contains("expected the end of the file after the raster, found 1 more bytes"));
  CHECK_THAT(parse_error_of(pgm, "P5\n1 1\n255\n\x01\x02"), Catch::Contains("found 1 more bytes"));
}

TEST_CASE("the camera file round trips and names its faults", "[perception][io][errors]") {
  Camera c;
  c.intrinsics = Intrinsics::from_fov(320, 240, 1.4);
  c.world_T_camera =
      Eigen::Translation3d(1, 2, 3) * Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized());
  const Camera back = parse_camera(format_camera(c));
  CHECK(back.intrinsics.fx == c.intrinsics.fx);
  CHECK(back.intrinsics.cy == c.intrinsics.cy);
  CHECK(back.world_T_camera.isApprox(c.world_T_camera, 1e-12));
  const auto cam = [](const std::string& t) { (void)parse_camera(t, "cam.txt"); };
  const std::string ok = "width 4\nheight 3\nfx 2\nfy 2\ncx 1\ncy 1\nposition 0 0 0\norientation 1 0 0 0\n";
  CHECK(parse_error_of(cam, ok).empty());
  CHECK_THAT(parse_error_of(cam, "width 4\nheight 3\nfx 0\n"),
             Catch::Contains("cam.txt:3:4: focal length fx must be positive"));
  CHECK_THAT(parse_error_of(cam, "width 4\nheight 3\nfx -2\n"), Catch::Contains("must be positive"));
  CHECK_THAT(parse_error_of(cam, "width 4\nwidth 4\n"),
             Catch::Contains("cam.txt:2:1: 'width' is given twice"));
  CHECK_THAT(parse_error_of(cam, "width 4.5\n"), Catch::Contains("whole number"));
  CHECK_THAT(parse_error_of(cam, "fx nan\n"),
             Catch::Contains("cam.txt:1:4: expected a finite decimal number"));
  CHECK_THAT(parse_error_of(cam, "zoom 3\n"), Catch::Contains("unknown key 'zoom'"));
  CHECK_THAT(parse_error_of(cam, "width 4\n"), Catch::Contains("the camera file has no 'height'"));
  CHECK_THAT(parse_error_of(cam, ok + "position 1 2\n"), Catch::Contains("given twice"));
  CHECK_THAT(parse_error_of(cam, "position 1 2\n"), Catch::Contains("'position' takes 3 numbers, found 2"));
  CHECK_THAT(parse_error_of(cam, "orientation 0 0 0 0\n"),
             Catch::Contains("expected a unit quaternion (norm within 1e-3 of 1), found norm 0"));
  CHECK_THAT(parse_error_of(cam, "orientation 2 0 0 0\n"), Catch::Contains("found norm 2"));
}

TEST_CASE("bad frames are refused clearly", "[perception][errors]") {
  Tracker tracker({green_model()});
  auto f = synthetic({{10, 10, 10, green, 1.0f}});
  CHECK_NOTHROW(tracker.detect(f));
  {
    auto g = f;
    g.depth = DepthImage(80, 60, 1.0f);
    CHECK_THROWS_WITH(tracker.detect(g), Catch::Contains("depth image is 80 x 60, the camera 160 x 120"));
    g = f;
    g.color = ColorImage(160, 100);
    CHECK_THROWS_WITH(tracker.detect(g), Catch::Contains("color image is 160 x 100"));
  }
  {
    auto g = f;
    g.depth.at(5, 7) = std::numeric_limits<float>::quiet_NaN();
    CHECK_THROWS_WITH(tracker.detect(g), Catch::Contains("depth at pixel (5, 7) is NaN"));
    g = f;
    g.depth.at(3, 2) = -0.5f;
    CHECK_THROWS_WITH(tracker.detect(g), Catch::Contains("depth at pixel (3, 2) is -0.5"));
    g = f;
    g.depth.at(0, 0) = std::numeric_limits<float>::infinity();
    CHECK_THROWS_WITH(tracker.detect(g), Catch::Contains("depth must be finite"));
  }
  for (double fx : {0.0, -100.0, std::numeric_limits<double>::quiet_NaN()}) {
    auto g = f;
    g.camera.intrinsics.fx = fx;
    CHECK_THROWS_WITH(tracker.detect(g), Catch::Contains("focal length fx must be positive"));
  }
  {
    auto g = f;
    g.camera.world_T_camera.linear() *= 2.0;
    CHECK_THROWS_WITH(tracker.detect(g), Catch::Contains("rigid"));
  }
  // empty and bad models
  auto m = green_model();
  m.color.sat_min = 0.9, m.color.sat_max = 0.2;
  CHECK_THROWS_WITH(Tracker({m}), Catch::Contains("color model of 'dish-green' is empty"));
  m = green_model();
  m.color.val_min = 0.8, m.color.val_max = 0.1;
  CHECK_THROWS_WITH(Tracker({m}), Catch::Contains("is empty"));
  m = green_model();
  m.color.hue_max = 400;
  CHECK_THROWS_WITH(Tracker({m}), Catch::Contains("hue bounds"));
  m = green_model();
  m.size.min_extent = 0.6;
  CHECK_THROWS_WITH(Tracker({m}), Catch::Contains("min <= max"));
  CHECK_THROWS_WITH(Tracker({}), Catch::Contains("at least one object model"));
  CHECK_THROWS_WITH(Tracker({green_model(), green_model()}), Catch::Contains("modelled twice"));
  // NaN from a driver becomes "no return", never a point
  const float raw[4] = {1.0f, std::numeric_limits<float>::quiet_NaN(), 0.0f, 2.0f};
  const auto d = to_depth_image(2, 2, raw);
  CHECK(d.data[1] == 0.0f);
}

TEST_CASE("the tracker reports the centroid of the largest cluster that passes the gate",
          "[perception][tracker]") {
  Tracker tracker({green_model()});
  // a 20x20 patch at 0.9 m (0.1 m above the floor), and a smaller one elsewhere
  const auto f = synthetic({{40, 30, 20, green, 0.9f}, {110, 80, 8, green, 0.9f}});
  const auto d = tracker.detect(f);
  REQUIRE(d[0].recognized);
  CHECK(d[0].points == 400);
  CHECK(d[0].color_points == 464);
  const auto& K = f.camera.intrinsics;
  const Eigen::Vector3d want = f.camera.world_T_camera * K.unproject(49.5, 39.5, 0.9);
  CHECK((d[0].position - want).norm() < 1e-6);  // float depth
  CHECK(d[0].position.z() == Approx(0.1));
  CHECK(d[0].area == Approx(400 * 0.81 / (K.fx * K.fy)));
  // too few points
  auto small = green_model();
  small.size.min_points = 500;
  CHECK(Tracker({small}).detect(f)[0].why == Rejection::TooFewPoints);
  // extent and area gates
  auto big = green_model();
  big.size.min_extent = 0.15;
  CHECK(Tracker({big}).detect(f)[0].why == Rejection::TooSmall);
  big = green_model();
  big.size.max_extent = 0.01;
  CHECK(Tracker({big}).detect(f)[0].why == Rejection::TooLarge);
  big = green_model();
  big.size.min_area = 1.0;
  CHECK(Tracker({big}).detect(f)[0].why == Rejection::TooLittleArea);
  // nothing of its colour: never a position
  const auto none = tracker.detect(synthetic({}));
  CHECK_FALSE(none[0].recognized);
  CHECK(none[0].why == Rejection::NoPoints);
  CHECK_FALSE(none[0].position.allFinite());
  // skin is not green, nor is grey
  CHECK_FALSE(
      tracker.detect(synthetic({{40, 30, 20, skin_color, 0.9f}, {10, 10, 30, grey, 0.8f}}))[0].recognized);
}

TEST_CASE("the tracker refuses objects cut by the border or partly hidden", "[perception][tracker]") {
  Tracker tracker({green_model()});
  CHECK(tracker.detect(synthetic({{0, 30, 20, green, 0.9f}}))[0].why == Rejection::AtBorder);
  // a grey occluder nearer the camera over half of the patch's outline
  auto f = synthetic({{40, 30, 20, green, 0.9f}});
  for (int v = 20; v < 60; ++v)
    for (int u = 50; u < 70; ++u) f.color.at(u, v) = grey, f.depth.at(u, v) = 0.5f;
  const auto d = tracker.detect(f);
  CHECK(d[0].why == Rejection::Occluded);
  CHECK(d[0].occluded > 0.3);
  TrackerOptions lax;
  lax.max_occluded = 1.0;
  CHECK(Tracker({green_model()}, lax).detect(f)[0].recognized);
  // the same patch next to a grey surface further away is not hidden
  auto g = synthetic({{40, 30, 20, green, 0.9f}});
  CHECK(tracker.detect(g)[0].occluded == 0.0);
  // a depth jump splits a colour region; pieces that fit the object's size are one object
  auto two = synthetic({{40, 30, 10, green, 0.9f}, {50, 30, 10, green, 0.95f}});
  const auto joined = tracker.detect(two);
  CHECK(joined[0].points == 200);
  auto tight = green_model();
  tight.size.max_extent = 0.08;
  CHECK(Tracker({tight}).detect(two)[0].points == 100);
}

TEST_CASE("a point cloud gives the same detection as the image it came from", "[perception][tracker]") {
  Tracker tracker({green_model()});
  const auto f = synthetic({{40, 30, 20, green, 0.9f}, {110, 80, 6, green, 0.9f}});
  Eigen::Matrix3Xd pts(3, static_cast<Eigen::Index>(f.depth.size()));
  std::vector<Rgb> cols;
  for (int v = 0; v < f.depth.height; ++v)
    for (int u = 0; u < f.depth.width; ++u) {
      pts.col(static_cast<Eigen::Index>(cols.size())) =
          f.camera.world_T_camera * f.camera.intrinsics.unproject(u, v, f.depth.at(u, v));
      cols.push_back(f.color.at(u, v));
    }
  const auto a = tracker.detect(f)[0];
  const auto b = tracker.detect_points(pts, cols)[0];
  REQUIRE(b.recognized);
  CHECK(b.points == a.points);
  CHECK((b.position - a.position).norm() < 1e-9);
  pts(1, 5) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(tracker.detect_points(pts, cols), Catch::Contains("point 5 of the cloud is not finite"));
  cols.pop_back();
  CHECK_THROWS_WITH(tracker.detect_points(pts, cols), Catch::Contains("points and"));
}

TEST_CASE("a frame directory round trips: written, read, tracked as in memory", "[perception][io]") {
  namespace fs = std::filesystem;
  const std::string dir = std::string(HIFES_TEST_TMP) + "/frames_t2";
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto script = hifes::sim::paper_task(2);
  script.duration = 3.0;
  const auto demo = hifes::sim::generate(script, 3);
  test::RenderedDemo rd(script, demo, 160, 120);
  auto& renderer = rd.renderer;
  auto& tracker = rd.tracker;
  auto& mem = rd.seq;
  std::vector<FrameEntry> entries;
  for (std::size_t f = 0; f < renderer.frames(); ++f) {
    const auto r = renderer.render(f, 3);
    entries.push_back(write_frame(dir, f, r.frame, renderer.camera().world_T_camera));
    tracker.append(mem, r.frame.time, tracker.detect(r.frame));
  }
  write_frame_directory(dir, renderer.camera(), {renderer.models(), script.places}, entries);
  const auto d = read_frame_directory(dir);
  REQUIRE(d.frames.size() == renderer.frames());
  REQUIRE(d.objects.models.size() == 2);
  CHECK(d.objects.models[0].size.min_area == renderer.models()[0].size.min_area);
  const auto seq = track_directory(d);
  REQUIRE(seq.frame_count() == mem.frame_count());
  REQUIRE(seq.places().size() == 2);
  // depth files hold millimetres, as the renderer does: the same detections
  for (std::size_t f = 0; f < seq.frame_count(); ++f)
    for (std::size_t k = 0; k < 2; ++k) {
      REQUIRE(seq.at(f, k).recognized == mem.at(f, k).recognized);
      if (seq.at(f, k).recognized) CHECK((seq.at(f, k).position - mem.at(f, k).position).norm() < 1e-3);
    }
  // a broken image is named with its files
  detail::write_binary(dir + "/" + entries[1].depth, "P5\n160 120\n65535\n");
  CHECK_THROWS_WITH(track_directory(d), Catch::Contains(entries[1].depth) && Catch::Contains("truncated"));
  detail::write_binary(dir + "/" + entries[1].depth, format_depth_pgm(DepthImage(80, 60)));
  CHECK_THROWS_WITH(track_directory(d), Catch::Contains("depth image is 80 x 60"));
}

TEST_CASE("frames.txt and objects.txt name their faults", "[perception][io][errors]") {
  const auto frames = [](const std::string& t) { (void)parse_frames(t, "frames.txt"); };
  const auto objects = [](const std::string& t) { (void)parse_objects(t, "objects.txt"); };
  CHECK(parse_error_of(frames, "0 a.ppm a.pgm\n0.1 b.ppm b.pgm 0 0 1 1 0 0 0\n").empty());
  CHECK_THAT(parse_error_of(frames, "0.2 a.ppm a.pgm\n0.1 b.ppm b.pgm\n"),
             Catch::Contains("frames.txt:2:1: time 0.1 does not come after"));
  CHECK_THAT(parse_error_of(frames, "0 ../a.ppm a.pgm\n"),
             Catch::Contains("frames.txt:1:3: image file '../a.ppm' must be a plain name"));
  CHECK_THAT(parse_error_of(frames, "0 a.ppm\n"), Catch::Contains("a frame line is"));
  CHECK_THAT(parse_error_of(frames, "nan a.ppm a.pgm\n"), Catch::Contains("expected the time"));
  CHECK_THAT(parse_error_of(frames, "# nothing\n"), Catch::Contains("lists no frame"));
  CHECK_THAT(parse_error_of(frames, "0 a.ppm a.pgm 0 0 1 0 0 0 0\n"),
             Catch::Contains("expected a unit quaternion"));
  // Not silently normalised: a pose written with a wrong quaternion is refused where it is.
  CHECK_THAT(parse_error_of(frames, "0 a.ppm a.pgm 0 0 1 0.5 0.5 0.5 0.1\n"),
             Catch::Contains(":1:") && Catch::Contains("found norm 0.87"));
  const std::string ok = "object dish-green hue 110 150 sat 0.5 1 val 0.2 1 points 15 extent 0 0.3 area 0\n";
  CHECK(parse_error_of(objects, ok + "place table 0 0 0 1 1 1\n").empty());
  CHECK_THAT(parse_error_of(objects, ok + ok),
             Catch::Contains("objects.txt:2:8: object 'dish-green' is given twice"));
  CHECK_THAT(parse_error_of(objects, ok + "place table 0 0 0 1 1 1\nplace table 0 0 0 2 2 2\n"),
             Catch::Contains("objects.txt:3:7: place 'table' is given twice"));
  {
    std::string many;
    for (int i = 0; i < 257; ++i)
      many +=
          "object d" + std::to_string(i) + " hue 110 150 sat 0.5 1 val 0.2 1 points 15 extent 0 0.3 area 0\n";
    CHECK_THAT(parse_error_of(objects, many),
               Catch::Contains("objects.txt:257:1: expected at most 256 object models"));
  }
  CHECK_THAT(parse_error_of(objects, "object d hue 1 2 sat 0.9 0.1 val 0 1 points 1 extent 0 1 area 0\n"),
             Catch::Contains("is empty"));
  CHECK_THAT(parse_error_of(objects, "object d hue 1 2 sat 0 1 value 0 1 points 1 extent 0 1 area 0\n"),
             Catch::Contains("expected 'val'"));
  CHECK_THAT(parse_error_of(objects, "object d hue 1 2\n"), Catch::Contains("18 words"));
  CHECK_THAT(parse_error_of(objects, "object d hue 1 2 sat 0 1 val 0 1 points 0 extent 0 1 area 0\n"),
             Catch::Contains("points must be"));
  CHECK_THAT(parse_error_of(objects, "place t 0 0 0 1 -1 1\n" + ok), Catch::Contains("min < max"));
  CHECK_THAT(parse_error_of(objects, "camera 1\n"), Catch::Contains("unknown keyword 'camera'"));
  CHECK_THAT(parse_error_of(objects, "place t 0 0 0 1 1 1\n"), Catch::Contains("models no object"));
}

namespace {
// A decoder for what format_png writes (one IDAT, zlib, fixed-Huffman deflate, filters None, Sub,
// Up), written from RFC 1950/1951 and the PNG specification, so the encoder is checked against
// the formats and not against itself. Returns the RGB bytes, or "" on any fault.
std::string decode_png(const std::string& png, int& width, int& height) {
  const auto be32 = [&](std::size_t at) {
    return static_cast<std::uint32_t>(static_cast<unsigned char>(png[at])) << 24 |
           static_cast<std::uint32_t>(static_cast<unsigned char>(png[at + 1])) << 16 |
           static_cast<std::uint32_t>(static_cast<unsigned char>(png[at + 2])) << 8 |
           static_cast<unsigned char>(png[at + 3]);
  };
  width = static_cast<int>(be32(16)), height = static_cast<int>(be32(20));
  const std::size_t idat = png.find("IDAT");
  if (idat == std::string::npos) return "";
  const std::string z = png.substr(idat + 4, be32(idat - 4));
  std::size_t bit = 16;          // after the 2-byte zlib header
  const auto get = [&](int n) {  // n bits, LSB first
    std::uint32_t v = 0;
    for (int k = 0; k < n; ++k, ++bit)
      v |= static_cast<std::uint32_t>((static_cast<unsigned char>(z[bit / 8]) >> (bit % 8)) & 1u) << k;
    return v;
  };
  const auto code = [&](int n, std::uint32_t c) {  // n more bits of a Huffman code, MSB first
    for (int k = 0; k < n; ++k) c = c << 1 | get(1);
    return c;
  };
  if (get(1) != 1 || get(2) != 1) return "";  // one final block, fixed codes
  static const unsigned len_base[29] = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                                        31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
  static const int len_extra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                    2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
  static const unsigned dist_base[30] = {1,    2,    3,    4,    5,    7,    9,    13,    17,    25,
                                         33,   49,   65,   97,   129,  193,  257,  385,   513,   769,
                                         1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
  static const int dist_extra[30] = {0, 0, 0, 0, 1, 1, 2, 2,  3,  3,  4,  4,  5,  5,  6,
                                     6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};
  std::string raw;
  while (bit / 8 < z.size()) {
    std::uint32_t c = code(7, 0), sym;
    if (c <= 0x17)
      sym = 256 + c;
    else if ((c = code(1, c)) >= 0x30 && c <= 0xbf)
      sym = c - 0x30;
    else if (c >= 0xc0 && c <= 0xc7)
      sym = 280 + c - 0xc0;
    else
      sym = 144 + code(1, c) - 0x190;
    if (sym < 256)
      raw.push_back(static_cast<char>(sym));
    else if (sym == 256)
      break;
    else {
      const std::size_t l = len_base[sym - 257] + get(len_extra[sym - 257]);
      const std::uint32_t dc = code(5, 0);
      if (dc >= 30) return "";
      const std::size_t dist = dist_base[dc] + get(dist_extra[dc]);
      if (dist > raw.size()) return "";
      for (std::size_t k = 0; k < l; ++k) raw.push_back(raw[raw.size() - dist]);
    }
  }
  const std::size_t stride = 3 * static_cast<std::size_t>(width);
  if (raw.size() != (stride + 1) * static_cast<std::size_t>(height)) return "";
  std::string rgb, above(stride, '\0');
  for (int v = 0; v < height; ++v) {
    const char f = raw[static_cast<std::size_t>(v) * (stride + 1)];
    std::string row = raw.substr(static_cast<std::size_t>(v) * (stride + 1) + 1, stride);
    for (std::size_t k = 0; k < stride; ++k) {
      const auto pred = f == 0   ? 0
                        : f == 1 ? (k >= 3 ? static_cast<unsigned char>(row[k - 3]) : 0)
                                 : static_cast<unsigned char>(above[k]);
      if (f < 0 || f > 2) return "";
      row[k] = static_cast<char>(static_cast<unsigned char>(row[k]) + pred);
    }
    rgb += row;
    above = row;
  }
  return rgb;
}
}  // namespace

TEST_CASE("format_png decodes to the image: long matches over the 32 KiB window, all three filters",
          "[perception][picture]") {
  // A 400 x 300 image (360 KB of pixels, many windows): a gradient, a repeated tile and noise.
  ColorImage img(400, 300);
  std::uint32_t x = 12345;
  for (int v = 0; v < img.height; ++v)
    for (int u = 0; u < img.width; ++u) {
      x = x * 1664525u + 1013904223u;
      const auto b = static_cast<std::uint8_t>(x >> 24);
      img.at(u, v) =
          v < 100 ? Rgb{static_cast<std::uint8_t>(u), static_cast<std::uint8_t>(v), 7}
          : v < 200
              ? Rgb{static_cast<std::uint8_t>((u % 37) * 5), static_cast<std::uint8_t>((v % 11) * 20), 99}
              : Rgb{b, static_cast<std::uint8_t>(b ^ 0x5a), static_cast<std::uint8_t>(u ^ v)};
    }
  int w = 0, h = 0;
  const std::string rgb = decode_png(format_png(img), w, h);
  REQUIRE(w == 400);
  REQUIRE(h == 300);
  REQUIRE(rgb.size() == 3u * 400u * 300u);
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < img.size(); ++i)
    wrong += rgb[3 * i] != static_cast<char>(img.data[i].r) ||
             rgb[3 * i + 1] != static_cast<char>(img.data[i].g) ||
             rgb[3 * i + 2] != static_cast<char>(img.data[i].b);
  CHECK(wrong == 0);
}

TEST_CASE("the detections picture is well-formed SVG with the frame and a box per object",
          "[perception][picture]") {
  auto script = hifes::sim::paper_task(2);
  RenderOptions ro;
  ro.intrinsics = Intrinsics::from_fov(160, 120, 1.4);
  DemoRenderer renderer(script, hifes::sim::generate(script, 1),
                        ro);  // a temporary: the renderer keeps its own copy
  Tracker tracker(renderer.models());
  const auto r = renderer.render(10, 1);
  const auto d = tracker.detect(r.frame);
  const std::string svg = detections_svg(r.frame, d, tracker.models());
  CHECK(test::xml::check(svg).empty());
  CHECK_THAT(svg, Catch::Contains("data:image/png;base64,iVBORw0KGgo"));  // a PNG signature
  CHECK_THAT(svg, Catch::Contains("dish-green: recognized at ("));
  CHECK_THAT(svg, Catch::Contains("dish-orange: recognized at ("));
  // the PNG itself: signature, IHDR of the right size, IEND
  const std::string png = format_png(r.frame.color);
  CHECK(png.substr(0, 8) == std::string("\x89PNG\r\n\x1a\n", 8));
  CHECK(png.substr(12, 4) == "IHDR");
  CHECK(static_cast<unsigned char>(png[19]) == 160);
  CHECK(png.substr(png.size() - 8, 4) == "IEND");
  CHECK(base64("Man") == "TWFu");
  CHECK(base64("Ma") == "TWE=");
  // Written to a stream as it is made: the same text, with a base64 longer than one 48 KiB piece.
  std::ostringstream streamed;
  write_detections_svg(streamed, r.frame, d, tracker.models());
  CHECK(streamed.str() == svg);
  std::string bytes(150001, '\0');  // three 48 KiB pieces and a short one, padded at the end only
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>((i * 7919u) >> 3);
  std::ostringstream b64;
  write_base64(b64, bytes);
  CHECK(b64.str() == base64(bytes));
  CHECK(b64.str().find('=') == b64.str().size() - 2);
}
