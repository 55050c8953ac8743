// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The on-disk form of an RGB-D recording (docs/perception.md): a directory with
/// `camera.txt` (format_camera()), `objects.txt` (the tracker's object models and the places),
/// `frames.txt` (one line per frame: time, colour file, depth file, and optionally the camera
/// pose of that frame) and the PPM / 16-bit PGM images. track_directory() runs the tracker on
/// it and gives the track sequence that `hifes observe` reads.

#include <hifes/detail/extern_template.hpp>
#include <hifes/perception/image.hpp>
#include <hifes/perception/tracker.hpp>
#include <hifes/track/sequence.hpp>

#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace hifes::perception {

/// @brief The objects file: models and places.
struct ObjectsFile {
  std::vector<ObjectModel> models;    ///< the tracker's object models, in objects.txt order
  std::vector<Place<double>> places;  ///< the places, as a track's
};

/// @brief One line of frames.txt.
struct FrameEntry {
  double time = 0.0;  ///< the frame's time (s)
  std::string color;  ///< the colour image's file name, relative to the directory
  std::string depth;  ///< the depth image's file name, relative to the directory
  std::optional<Eigen::Isometry3d> world_T_camera;  ///< this frame's pose, if not the camera file's
  std::size_t line = 0;                             ///< its line in frames.txt (0: not read from one)
};

/// @brief The text of an objects file.
[[nodiscard]] HIFES_INLINE std::string format_objects(const ObjectsFile& f)
#if HIFES_BODIES
{
  using ::hifes::detail::format_number;
  std::string s =
      "# hifes objects 1\n# object NAME hue MIN MAX sat MIN MAX val MIN MAX points MIN extent MIN MAX area "
      "MIN\n"
      "# place NAME XMIN YMIN ZMIN XMAX YMAX ZMAX\n";
  for (const auto& m : f.models) {
    const auto& c = m.color;
    s += "object " + m.name + " hue " + format_number(c.hue_min) + " " + format_number(c.hue_max) + " sat " +
         format_number(c.sat_min) + " " + format_number(c.sat_max) + " val " + format_number(c.val_min) +
         " " + format_number(c.val_max) + " points " + std::to_string(m.size.min_points) + " extent " +
         format_number(m.size.min_extent) + " " + format_number(m.size.max_extent) + " area " +
         format_number(m.size.min_area) + "\n";
  }
  for (const auto& p : f.places) {
    s += "place " + p.name;
    for (int i = 0; i < 3; ++i) s += " " + format_number(p.min[i]);
    for (int i = 0; i < 3; ++i) s += " " + format_number(p.max[i]);
    s += "\n";
  }
  return s;
}
#else
    ;
#endif

/// @brief Parses an objects file. @throws ParseError naming the line and column of the fault
/// (unknown keyword, missing or bad number, empty colour model, bad gate, duplicate name).
[[nodiscard]] HIFES_INLINE ObjectsFile parse_objects(const std::string& text,
                                                     const std::string& source = "<objects>")
#if HIFES_BODIES
{
  ObjectsFile f;
  using ::hifes::detail::fail_parse;
  detail::for_each_line(text, [&](std::size_t line, const std::vector<::hifes::detail::Field>& w) {
    const std::string key(w[0].text);
    if (key == "object") {
      static const char* const layout[] = {"hue", "",       "", "sat",    "", "", "val",  "",
                                           "",    "points", "", "extent", "", "", "area", ""};
      if (w.size() != 18)
        fail_parse(
            source, line, w[0].column,
            "an object line has 18 words (see the comment at the top), found " + std::to_string(w.size()));
      for (std::size_t i = 0; i < 16; ++i)
        if (*layout[i] != '\0' && w[2 + i].text != layout[i])
          fail_parse(
              source, line, w[2 + i].column,
              std::string("expected '") + layout[i] + "', found " + ::hifes::detail::quote(w[2 + i].text));
      const auto num = [&](std::size_t i) {
        const auto v = ::hifes::detail::parse_decimal(w[i].text);
        if (!v)
          fail_parse(source, line, w[i].column,
                     "expected a finite decimal number, found " + ::hifes::detail::quote(w[i].text));
        return *v;
      };
      ObjectModel m;
      m.name = std::string(w[1].text);
      m.color = HsvRange{num(3), num(4), num(6), num(7), num(9), num(10)};
      const double pts = num(12);
      if (pts < 1 || pts != std::floor(pts) || pts > 1e9)
        fail_parse(source, line, w[12].column, "points must be a whole number >= 1");
      m.size.min_points = static_cast<std::size_t>(pts);
      m.size.min_extent = num(14), m.size.max_extent = num(15), m.size.min_area = num(17);
      try {
        m.name = canonical_name(m.name);
        m.color.check(m.name);
        m.size.check(m.name);
      } catch (const InvalidArgument& e) {
        fail_parse(source, line, w[1].column, e.message());
      }
      for (const auto& o : f.models)
        if (o.name == m.name) fail_parse(source, line, w[1].column, "object '" + m.name + "' is given twice");
      // The tracker's work per frame is models x pixels: 256 models of a 640 x 480 frame is 79 M tests.
      if (f.models.size() >= 256)
        ::hifes::detail::fail_limit(source, line, w[0].column,
                                    "expected at most 256 object models, found more");
      f.models.push_back(m);
    } else if (key == "place") {
      if (w.size() != 8)
        fail_parse(source, line, w[0].column, "a place line is: place NAME XMIN YMIN ZMIN XMAX YMAX ZMAX");
      const auto v = detail::numbers(w, 2, 6, source, line);
      Place<double> p;
      try {
        p.name = canonical_name(std::string(w[1].text));
      } catch (const InvalidArgument& e) {
        fail_parse(source, line, w[1].column, e.message());
      }
      p.min = Eigen::Vector3d(v[0], v[1], v[2]), p.max = Eigen::Vector3d(v[3], v[4], v[5]);
      if (!(p.min.array() < p.max.array()).all())
        fail_parse(source, line, w[2].column, "a place needs min < max on every axis");
      for (const auto& q : f.places)
        if (q.name == p.name) fail_parse(source, line, w[1].column, "place '" + p.name + "' is given twice");
      f.places.push_back(p);
    } else {
      fail_parse(source, line, w[0].column, "unknown keyword '" + key + "' (expected object or place)");
    }
  });
  if (f.models.empty()) fail_parse(source, 1, 1, "the objects file models no object");
  return f;
}
#else
    ;
#endif

/// @brief The text of frames.txt.
[[nodiscard]] HIFES_INLINE std::string format_frames(const std::vector<FrameEntry>& frames)
#if HIFES_BODIES
{
  using ::hifes::detail::format_number;
  std::string s =
      "# hifes frames 1\n# time color depth [x y z qw qx qy qz: this frame's camera pose, else "
      "camera.txt's]\n";
  for (const auto& f : frames) {
    s += format_number(f.time) + " " + f.color + " " + f.depth;
    if (f.world_T_camera) {
      const Eigen::Vector3d t = f.world_T_camera->translation();
      const Eigen::Quaterniond q(f.world_T_camera->linear());
      for (double x : {t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z()}) s += " " + format_number(x);
    }
    s += "\n";
  }
  return s;
}
#else
    ;
#endif

/// @brief Parses frames.txt. Times must increase strictly; file names must be plain names in the
/// directory (no '/', no "..").
/// @throws ParseError naming the line and column of the fault.
[[nodiscard]] HIFES_INLINE std::vector<FrameEntry> parse_frames(const std::string& text,
                                                                const std::string& source = "<frames>")
#if HIFES_BODIES
{
  std::vector<FrameEntry> out;
  using ::hifes::detail::fail_parse;
  detail::for_each_line(text, [&](std::size_t line, const std::vector<::hifes::detail::Field>& w) {
    if (w.size() != 3 && w.size() != 10)
      fail_parse(source, line, w[0].column, "a frame line is: time color depth [x y z qw qx qy qz]");
    FrameEntry e;
    e.line = line;
    const auto t = ::hifes::detail::parse_decimal(w[0].text);
    if (!t)
      fail_parse(source, line, w[0].column,
                 "expected the time in seconds, found " + ::hifes::detail::quote(w[0].text));
    if (!out.empty() && !(*t > out.back().time))
      fail_parse(source, line, w[0].column,
                 "time " + std::string(w[0].text) + " does not come after the previous frame's " +
                     ::hifes::detail::format_number(out.back().time));
    e.time = *t;
    for (std::size_t i : {std::size_t{1}, std::size_t{2}}) {
      const std::string name(w[i].text);
      if (name.find('/') != std::string::npos || name.find('\\') != std::string::npos || name == "." ||
          name == "..")
        fail_parse(
            source, line, w[i].column,
            "image file " + ::hifes::detail::quote(name) + " must be a plain name in the frame directory");
      (i == 1 ? e.color : e.depth) = name;
    }
    if (w.size() == 10) {
      const auto v = detail::numbers(w, 3, 7, source, line);
      Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
      if (std::abs(q.norm() - 1.0) > 1e-3)
        fail_parse(source, line, w[6].column,
                   "expected a unit quaternion (norm within 1e-3 of 1), found norm " +
                       ::hifes::detail::format_number(q.norm()));
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.linear() = q.normalized().toRotationMatrix();
      T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
      e.world_T_camera = T;
    }
    out.push_back(e);
  });
  if (out.empty()) fail_parse(source, 1, 1, "frames.txt lists no frame");
  if (out.size() > SequenceLimits::max_observations) {
    ::hifes::detail::fail_limit(source, 0, 0,
                                "expected at most " + std::to_string(SequenceLimits::max_observations) +
                                    " frames, found " + std::to_string(out.size()));
  }
  return out;
}
#else
    ;
#endif

/// @brief A frame directory, read: its camera, objects and frame list.
struct FrameDirectory {
  std::string path;                ///< the directory
  Camera camera;                   ///< its camera.txt
  ObjectsFile objects;             ///< its objects.txt
  std::vector<FrameEntry> frames;  ///< its frames.txt, in time order

  /// @brief Loads frame @p i (images and pose). @throws InvalidArgument / ParseError on a bad
  /// file, or when the images do not fit the camera (check_frame()).
  [[nodiscard]] RgbdFrame load(std::size_t i) const {
    HIFES_REQUIRE(i < frames.size(), "frame " + std::to_string(i) + " is beyond the " +
                                         std::to_string(frames.size()) + " listed");
    RgbdFrame f;
    f.time = frames[i].time;
    f.color = read_ppm(path + "/" + frames[i].color);
    f.depth = read_depth_pgm(path + "/" + frames[i].depth);
    f.camera = camera;
    if (frames[i].world_T_camera) f.camera.world_T_camera = *frames[i].world_T_camera;
    try {
      check_frame(f.color, f.depth, f.camera);
    } catch (const InvalidArgument& e) {
      ::hifes::detail::fail_parse(
          path + "/frames.txt", frames[i].line, 0,
          frames[i].color + " and " + frames[i].depth + " do not fit the camera: " + e.message());
    }
    return f;
  }
};

/// @brief Reads the text files of a frame directory (images are read frame by frame by load()).
/// @throws InvalidArgument / ParseError naming the file and line.
[[nodiscard]] HIFES_INLINE FrameDirectory read_frame_directory(const std::string& dir)
#if HIFES_BODIES
{
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    ::hifes::detail::fail_input(dir + ": is not a frame directory (" +
                                (std::filesystem::exists(dir, ec) ? "not a directory" : "no such directory") +
                                ")");
  }
  FrameDirectory d;
  d.path = dir;
  d.camera = read_camera(dir + "/camera.txt");
  d.camera.check();
  d.objects =
      parse_objects(read_text_file(dir + "/objects.txt", input_limits::frame_text), dir + "/objects.txt");
  d.frames = parse_frames(read_text_file(dir + "/frames.txt", input_limits::frame_text), dir + "/frames.txt");
  return d;
}
#else
    ;
#endif

/// @brief Writes one frame's images as NNNNNN.ppm and NNNNNN.pgm in @p dir and returns its entry
/// (with the pose when it differs from @p default_pose).
HIFES_INLINE FrameEntry write_frame(const std::string& dir, std::size_t index, const RgbdFrame& f,
                                    const Eigen::Isometry3d& default_pose)
#if HIFES_BODIES
{
  char base[32];
  std::snprintf(base, sizeof base, "%06zu", index);
  FrameEntry e;
  e.time = f.time;
  e.color = std::string(base) + ".ppm";
  e.depth = std::string(base) + ".pgm";
  write_ppm(dir + "/" + e.color, f.color);
  write_depth_pgm(dir + "/" + e.depth, f.depth);
  if (!(f.camera.world_T_camera.matrix() == default_pose.matrix()))
    e.world_T_camera = f.camera.world_T_camera;
  return e;
}
#else
    ;
#endif

/// @brief Writes the text files of a frame directory: camera.txt, objects.txt and frames.txt
/// (the images are written frame by frame with write_frame()).
HIFES_INLINE void write_frame_directory(const std::string& dir, const Camera& camera,
                                        const ObjectsFile& objects, const std::vector<FrameEntry>& frames)
#if HIFES_BODIES
{
  detail::write_binary(dir + "/camera.txt", format_camera(camera));
  detail::write_binary(dir + "/objects.txt", format_objects(objects));
  detail::write_binary(dir + "/frames.txt", format_frames(frames));
}
#else
    ;
#endif

/// @brief Runs @p tracker (made from the directory's models) over every frame of @p d.
/// @throws InvalidArgument / ParseError on the first bad frame, naming its files.
[[nodiscard]] HIFES_INLINE TrackSequence<double> track_directory(const FrameDirectory& d,
                                                                 const TrackerOptions& opt = {})
#if HIFES_BODIES
{
  Tracker tracker(d.objects.models, opt);
  auto seq = tracker.make_sequence();
  for (const auto& p : d.objects.places) seq.add_place(p.name, p.min, p.max);
  seq.reserve_frames(d.frames.size());
  for (std::size_t i = 0; i < d.frames.size(); ++i) {
    const auto f = d.load(i);
    tracker.append(seq, f.time, tracker.detect(f));
  }
  return seq;
}
#else
    ;
#endif

}  // namespace hifes::perception
