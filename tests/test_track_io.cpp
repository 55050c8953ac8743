// SPDX-License-Identifier: BSD-3-Clause
#include "helpers.hpp"

#include <fstream>

using Catch::Matchers::Contains;
using test::parse;
using test::parse_error;

namespace {
const std::string head = "# hifes-track 1\ntime,object,recognized,x,y,z\n";
const std::string ok_rows = "0.0,a,1,0,0,0\n0.0,b,1,1,0,0\n";
}  // namespace

TEST_CASE("track reader reads the format's own example", "[track_io]") {
  const auto s = parse(
      "# hifes-track 1\n# frame world\n# place table -0.40 -0.60 0.60 0.40 0.60 0.80\n"
      "# place shelf  0.80  1.00 0.90 1.40 1.60 1.30\n# a comment\n"
      "time,object,recognized,x,y,z\n0.000,dish-green,1,0.101,0.202,0.712\n"
      "0.000,dish-orange,1,0.151,-0.203,0.713\n0.033,dish-green,0,,,\n0.033,dish-orange,1,0.160,-0.190,0.713\n");
  REQUIRE(s.object_count() == 2);
  REQUIRE(s.frame_count() == 2);
  CHECK(s.frame_name() == "world");
  CHECK(s.places().size() == 2);
  CHECK(s.places()[1].name == "shelf");
  CHECK(s.places()[1].max.z() == 1.30);
  CHECK(s.at(1, 0).recognized == false);
  CHECK(s.at(1, 1).position.y() == -0.190);
  CHECK(s.time(1) == 0.033);
}

TEST_CASE("track reader: columns in any order with extras", "[track_io]") {
  const auto s = parse("# hifes-track 1\r\n\r\nz,object,time,x,extra,recognized,y\r\n0.5,Dish-A,0,1,foo,1,2\r\n\r\n");
  REQUIRE(s.object_count() == 1);
  CHECK(s.object_names()[0] == "dish-a");
  CHECK(s.at(0, 0).position == Eigen::Vector3d(1, 2, 0.5));
}

TEST_CASE("track reader: params are kept", "[track_io]") {
  const auto s = parse("# hifes-track 1\n# param d_near 0.15\n# param v_thr 0.1\n" + head.substr(16) + ok_rows);
  CHECK(s.params().at("d_near") == 0.15);
  CHECK(s.params().at("v_thr") == 0.1);
}

TEST_CASE("track reader rejects a wrong first line", "[track_io][errors]") {
  CHECK_THAT(parse_error("time,object,recognized,x,y,z\n0,a,1,0,0,0\n"),
             Contains("t.csv:1:1:") && Contains("expected '# hifes-track 1'"));
  CHECK_THAT(parse_error("# hifes-track 2\n"), Contains("t.csv:1:15:") && Contains("version 1"));
}

TEST_CASE("track reader rejects an empty file", "[track_io][errors]") {
  CHECK_THAT(parse_error(""), Contains("t.csv:1:1:") && Contains("empty file"));
  CHECK_THAT(parse_error("# hifes-track 1\n"), Contains("t.csv:") && Contains("header"));
  CHECK_THAT(parse_error(head), Contains("t.csv:3:1:") && Contains("at least one data row"));
}

TEST_CASE("track reader rejects a missing required column", "[track_io][errors]") {
  CHECK_THAT(parse_error("# hifes-track 1\ntime,object,x,y,z\n0,a,0,0,0\n"),
             Contains("t.csv:2:1:") && Contains("'recognized'"));
  CHECK_THAT(parse_error("# hifes-track 1\ntime,object,recognized,x,y,y\n"), Contains("t.csv:2:") && Contains("twice"));
}

TEST_CASE("track reader rejects a non-numeric time", "[track_io][errors]") {
  CHECK_THAT(parse_error(head + "abc,a,1,0,0,0\n"), Contains("t.csv:3:1:") && Contains("found 'abc'"));
  CHECK_THAT(parse_error(head + "0x1,a,1,0,0,0\n"), Contains("t.csv:3:1:"));
  CHECK_THAT(parse_error(head + "nan,a,1,0,0,0\n"), Contains("t.csv:3:1:") && Contains("'nan'"));
}

TEST_CASE("track reader rejects time going back", "[track_io][errors]") {
  CHECK_THAT(parse_error(head + "0.1,a,1,0,0,0\n0.05,a,1,0,0,0\n"), Contains("t.csv:4:1:") && Contains("time goes back"));
}

TEST_CASE("track reader rejects an object twice in one frame", "[track_io][errors]") {
  CHECK_THAT(parse_error(head + "0,a,1,0,0,0\n0,A,1,0,0,0\n"), Contains("t.csv:4:3:") && Contains("'a' twice"));
  CHECK_THAT(parse_error(head + ok_rows + "1,a,1,0,0,0\n1,b,0,,,\n1,b,0,,,\n"), Contains("t.csv:7:3:") && Contains("twice"));
}

TEST_CASE("track reader rejects an object missing from a frame", "[track_io][errors]") {
  CHECK_THAT(parse_error(head + ok_rows + "1,a,1,0,0,0\n2,a,1,0,0,0\n2,b,1,0,0,0\n"),
             Contains("t.csv:6:1:") && Contains("'b'") && Contains("from line 5"));
  CHECK_THAT(parse_error(head + ok_rows + "1,b,1,0,0,0\n"), Contains("t.csv:6:1:") && Contains("'a'"));
  CHECK_THAT(parse_error(head + ok_rows + "1,a,1,0,0,0\n1,b,1,0,0,0\n1,c,1,0,0,0\n"),
             Contains("t.csv:7:3:") && Contains("unknown object 'c'"));
}

TEST_CASE("track reader rejects an invalid object name", "[track_io][errors]") {
  CHECK_THAT(parse_error(head + "0,1dish,1,0,0,0\n"), Contains("t.csv:3:3:") && Contains("'1dish'"));
  CHECK_THAT(parse_error(head + "0,dish?,1,0,0,0\n"), Contains("t.csv:3:3:"));
  CHECK_THAT(parse_error(head + "0,,1,0,0,0\n"), Contains("t.csv:3:3:"));
}

TEST_CASE("track reader rejects recognized other than 0 or 1", "[track_io][errors]") {
  CHECK_THAT(parse_error(head + "0,a,2,0,0,0\n"), Contains("t.csv:3:5:") && Contains("recognized 0 or 1"));
  CHECK_THAT(parse_error(head + "0,a,yes,0,0,0\n"), Contains("t.csv:3:5:"));
}

TEST_CASE("track reader rejects a NaN or infinite coordinate", "[track_io][errors]") {
  CHECK_THAT(parse_error(head + "0,a,1,nan,0,0\n"), Contains("t.csv:3:7:") && Contains("coordinate x"));
  CHECK_THAT(parse_error(head + "0,a,1,0,inf,0\n"), Contains("t.csv:3:9:") && Contains("coordinate y"));
  CHECK_THAT(parse_error(head + "0,a,1,0,0,1e999\n"), Contains("t.csv:3:11:") && Contains("coordinate z"));
}

TEST_CASE("track reader rejects a coordinate missing where recognized is 1", "[track_io][errors]") {
  CHECK_THAT(parse_error(head + "0,a,1,0,,0\n"), Contains("t.csv:3:9:") && Contains("empty field"));
  CHECK_THAT(parse_error(head + "0,a,1,0,0\n"), Contains("t.csv:3:10:") && Contains("expected 6 fields"));
}

TEST_CASE("track reader rejects a malformed place directive", "[track_io][errors]") {
  const std::string tail = "time,object,recognized,x,y,z\n0,a,1,0,0,0\n";
  CHECK_THAT(parse_error("# hifes-track 1\n# place shelf 0 0 0 1 1\n" + tail), Contains("t.csv:2:") && Contains("6 numbers"));
  CHECK_THAT(parse_error("# hifes-track 1\n# place shelf 0 0 0 1 one 1\n" + tail), Contains("t.csv:2:23:") && Contains("'one'"));
  CHECK_THAT(parse_error("# hifes-track 1\n# place 9shelf 0 0 0 1 1 1\n" + tail), Contains("t.csv:2:9:"));
  CHECK_THAT(parse_error("# hifes-track 1\n# place shelf 0 0 2 1 1 1\n" + tail), Contains("t.csv:2:") && Contains("max >= min"));
  CHECK_THAT(parse_error("# hifes-track 1\n# place s 0 0 0 1 1 1\n# place S 0 0 0 1 1 1\n" + tail), Contains("t.csv:3:9:") && Contains("again"));
  CHECK_THAT(parse_error("# hifes-track 1\n# place s 0 0 0 1 1 1 7\n" + tail), Contains("t.csv:2:23:"));
  CHECK_THAT(parse_error("# hifes-track 1\n# param d_near abc\n" + tail), Contains("t.csv:2:16:"));
  // A decimal printed with all its digits (more than 64 characters) is a valid number.
  {
    const std::string x = "0.25" + std::string(100, '0') + "1";
    const auto seq = parse("# hifes-track 1\ntime,object,recognized,x,y,z\n0,a,1," + x + ",0,0\n");
    CHECK(seq.at(0, 0).position.x() == 0.25);
  }
  // A parameter given twice would leave the reader to pick one: refused at the second.
  CHECK_THAT(parse_error("# hifes-track 1\n# param d_near 0.1\n# param v_thr 0.1\n# param d_near 0.2\n" + tail),
             Contains("t.csv:4:9: expected each parameter once, found 'd_near' again (first at line 2)"));
  // An object may not share a place's name: the plan could not tell them apart.
  CHECK_THAT(parse_error("# hifes-track 1\n# place shelf 0 0 0 1 1 1\ntime,object,recognized,x,y,z\n0,shelf,1,0,0,0\n"),
             Contains("t.csv:4:3: expected an object name that no place has, found 'shelf', the place of line 2"));
}

TEST_CASE("track reader rejects comments after the header and overlong lines", "[track_io][errors]") {
  CHECK_THAT(parse_error(head + "# late\n"), Contains("t.csv:3:1:"));
  CHECK_THAT(parse_error(head + std::string(hifes::max_track_line_bytes + 10, 'x')), Contains("t.csv:3:") && Contains("at most"));
}

TEST_CASE("track reader: visible_fraction extension column", "[track_io]") {
  const auto s = parse("# hifes-track 1\ntime,object,recognized,x,y,z,visible_fraction\n0,a,1,0,0,0,0.4\n0,b,1,0,0,0,\n0,c,0,,,,\n");
  REQUIRE(s.at(0, 0).visible_fraction);
  CHECK(*s.at(0, 0).visible_fraction == 0.4);
  CHECK_FALSE(s.at(0, 1).visible_fraction);
  CHECK_THAT(parse_error("# hifes-track 1\ntime,object,recognized,x,y,z,visible_fraction\n0,a,1,0,0,0,1.5\n"),
             Contains("t.csv:3:13:") && Contains("visible_fraction"));
}

TEMPLATE_TEST_CASE("track write then read gives an equal sequence", "[track_io]", float, double) {
  using S = TestType;
  hifes::TrackSequence<S> seq({"dish-green", "Cup_2"});
  seq.add_place("shelf", {S(0.8), S(1.0), S(0.9)}, {S(1.4), S(1.6), S(1.3)});
  seq.add_place("table", {S(-0.4), S(-0.6), S(0.6)}, {S(0.4), S(0.6), S(0.8)});
  seq.set_param("d_near", 0.125);
  seq.set_param("v_thr", 0.0123456789);
  seq.set_frame_name("world");
  std::uint32_t state = 7;
  const auto rnd = [&] {
    state = state * 1664525u + 1013904223u;
    return static_cast<S>(state >> 8) / static_cast<S>(1 << 24) - S(0.5);
  };
  for (int i = 0; i < 200; ++i) {
    hifes::Observation<S> a = hifes::Observation<S>::seen({rnd(), rnd(), rnd()});
    hifes::Observation<S> b = i % 7 == 3 ? hifes::Observation<S>::unseen() : hifes::Observation<S>::seen({rnd(), rnd(), rnd()});
    if (i % 5 == 0) a.visible_fraction = rnd() + S(0.5);
    seq.append_frame(static_cast<S>(i) / S(30) + rnd() * S(0.001), {a, b});
  }
  std::stringstream ss;
  hifes::write_track(ss, seq);
  const auto back = hifes::read_track<S>(ss, "roundtrip");
  CHECK(back == seq);
  CHECK(back.places() == seq.places());
  CHECK(back.params() == seq.params());
  CHECK(back.has_visible_fraction());
}

TEST_CASE("track file read and write through the file system", "[track_io]") {
  const std::string path = std::string(HIFES_TEST_TMP) + "/io.csv";
  const auto s = parse(head + ok_rows);
  hifes::write_track_file(path, s);
  CHECK(hifes::read_track_file(path) == s);
  CHECK_THROWS_AS(hifes::read_track_file(path + ".missing"), hifes::InvalidArgument);
}
