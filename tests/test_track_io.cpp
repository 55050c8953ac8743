// SPDX-License-Identifier: BSD-3-Clause
#include "helpers.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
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
      "0.000,dish-orange,1,0.151,-0.203,0.713\n0.033,dish-green,0,,,\n0.033,dish-orange,1,0.160,-0.190,0."
      "713\n");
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
  const auto s =
      parse("# hifes-track 1\r\n\r\nz,object,time,x,extra,recognized,y\r\n0.5,Dish-A,0,1,foo,1,2\r\n\r\n");
  REQUIRE(s.object_count() == 1);
  CHECK(s.object_names()[0] == "dish-a");
  CHECK(s.at(0, 0).position == Eigen::Vector3d(1, 2, 0.5));
}

TEST_CASE("track reader: params are kept", "[track_io]") {
  const auto s =
      parse("# hifes-track 1\n# param d_near 0.15\n# param v_thr 0.1\n" + head.substr(16) + ok_rows);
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
  CHECK_THAT(parse_error("# hifes-track 1\ntime,object,recognized,x,y,y\n"),
             Contains("t.csv:2:") && Contains("twice"));
}

TEST_CASE("track reader rejects a non-numeric time", "[track_io][errors]") {
  CHECK_THAT(parse_error(head + "abc,a,1,0,0,0\n"), Contains("t.csv:3:1:") && Contains("found 'abc'"));
  CHECK_THAT(parse_error(head + "0x1,a,1,0,0,0\n"), Contains("t.csv:3:1:"));
  CHECK_THAT(parse_error(head + "nan,a,1,0,0,0\n"), Contains("t.csv:3:1:") && Contains("'nan'"));
}

TEST_CASE("track reader rejects time going back", "[track_io][errors]") {
  CHECK_THAT(parse_error(head + "0.1,a,1,0,0,0\n0.05,a,1,0,0,0\n"),
             Contains("t.csv:4:1:") && Contains("time goes back"));
}

TEST_CASE("track reader rejects an object twice in one frame", "[track_io][errors]") {
  CHECK_THAT(parse_error(head + "0,a,1,0,0,0\n0,A,1,0,0,0\n"),
             Contains("t.csv:4:3:") && Contains("'a' twice"));
  CHECK_THAT(parse_error(head + ok_rows + "1,a,1,0,0,0\n1,b,0,,,\n1,b,0,,,\n"),
             Contains("t.csv:7:3:") && Contains("twice"));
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
  CHECK_THAT(parse_error("# hifes-track 1\n# place shelf 0 0 0 1 1\n" + tail),
             Contains("t.csv:2:") && Contains("6 numbers"));
  CHECK_THAT(parse_error("# hifes-track 1\n# place shelf 0 0 0 1 one 1\n" + tail),
             Contains("t.csv:2:23:") && Contains("'one'"));
  CHECK_THAT(parse_error("# hifes-track 1\n# place 9shelf 0 0 0 1 1 1\n" + tail), Contains("t.csv:2:9:"));
  CHECK_THAT(parse_error("# hifes-track 1\n# place shelf 0 0 2 1 1 1\n" + tail),
             Contains("t.csv:2:") && Contains("max >= min"));
  CHECK_THAT(parse_error("# hifes-track 1\n# place s 0 0 0 1 1 1\n# place S 0 0 0 1 1 1\n" + tail),
             Contains("t.csv:3:9:") && Contains("again"));
  CHECK_THAT(parse_error("# hifes-track 1\n# place s 0 0 0 1 1 1 7\n" + tail), Contains("t.csv:2:23:"));
  CHECK_THAT(parse_error("# hifes-track 1\n# param d_near abc\n" + tail), Contains("t.csv:2:16:"));
  // A decimal printed with all its digits (more than 64 characters) is a valid number.
  {
    const std::string x = "0.25" + std::string(100, '0') + "1";
    const auto seq = parse("# hifes-track 1\ntime,object,recognized,x,y,z\n0,a,1," + x + ",0,0\n");
    CHECK(seq.at(0, 0).position.x() == 0.25);
  }
  // A parameter given twice would leave the reader to pick one: refused at the second.
  CHECK_THAT(
      parse_error("# hifes-track 1\n# param d_near 0.1\n# param v_thr 0.1\n# param d_near 0.2\n" + tail),
      Contains("t.csv:4:9: expected each parameter once, found 'd_near' again (first at line 2)"));
  // An object may not share a place's name: the plan could not tell them apart.
  CHECK_THAT(
      parse_error(
          "# hifes-track 1\n# place shelf 0 0 0 1 1 1\ntime,object,recognized,x,y,z\n0,shelf,1,0,0,0\n"),
      Contains("t.csv:4:3: expected an object name that no place has, found 'shelf', the place of line 2"));
}

TEST_CASE("track reader rejects comments after the header and overlong lines", "[track_io][errors]") {
  CHECK_THAT(parse_error(head + "# late\n"), Contains("t.csv:3:1:"));
  CHECK_THAT(parse_error(head + std::string(hifes::max_track_line_bytes + 10, 'x')),
             Contains("t.csv:3:") && Contains("at most"));
}

TEST_CASE("track reader: visible_fraction extension column", "[track_io]") {
  const auto s = parse(
      "# hifes-track "
      "1\ntime,object,recognized,x,y,z,visible_fraction\n0,a,1,0,0,0,0.4\n0,b,1,0,0,0,\n0,c,0,,,,\n");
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
    hifes::Observation<S> b =
        i % 7 == 3 ? hifes::Observation<S>::unseen() : hifes::Observation<S>::seen({rnd(), rnd(), rnd()});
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

TEST_CASE("numbers: the reader's fast path gives the double from_chars gives and refuses what it refuses",
          "[track_io][numbers]") {
  using hifes::detail::parse_decimal;
  // from_chars (with is_decimal's grammar) is the reference the fast path must equal bit for bit
  const auto reference = [](const std::string& s) -> std::optional<double> {
    if (!hifes::detail::is_decimal(s)) return std::nullopt;
    std::string_view t = s;
    if (t.front() == '+') t.remove_prefix(1);
    double v = 0.0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (r.ec != std::errc() || r.ptr != t.data() + t.size() || !std::isfinite(v)) return std::nullopt;
    return v;
  };
  const auto same = [&](const std::string& s) {
    const auto a = parse_decimal(s), b = reference(s);
    if (a.has_value() != b.has_value()) return false;
    return !a || std::memcmp(&*a, &*b, sizeof(double)) == 0;  // -0.0 and 0.0 differ
  };
  for (const char* s : {"0",
                        "-0",
                        "+0",
                        "-0.0",
                        "1.",
                        ".5",
                        "-.5",
                        "0.1",
                        "0.7100000000000001",
                        "1e22",
                        "1e-22",
                        "1e23",
                        "9e-23",
                        "123456789012345",
                        "1234567890123456",
                        "123456789012345.6",
                        "-5e-04",
                        "2.5E+3",
                        "1e0",
                        "1e",
                        "e5",
                        ".",
                        "-",
                        "+-1",
                        "--1",
                        "1.2.3",
                        "1e+",
                        "1e5.5",
                        "0x10",
                        "nan",
                        "inf",
                        "1,5",
                        " 1",
                        "1 ",
                        "",
                        "00000000000000000001",
                        "1e0000000000000000001"}) {
    INFO(s);
    CHECK(same(s));
  }
  hifes::detail::Rng rng(17);
  const auto below = [&](std::uint64_t n) { return rng.next() % n; };
  int checked = 0;
  for (int i = 0; i < 100000; ++i) {
    std::string s;
    if (below(2) == 0) s += below(5) == 0 ? '+' : '-';
    const std::uint64_t len = 1 + below(18), dot = below(len + 2);
    for (std::uint64_t j = 0; j < len; ++j) {
      if (j == dot) s += '.';
      s += static_cast<char>('0' + below(10));
    }
    if (below(3) == 0) {
      s += below(2) == 0 ? 'e' : 'E';
      if (below(3) != 0) s += below(2) == 0 ? '-' : '+';
      s += std::to_string(below(40));
    }
    if (below(5) == 0) {  // what the writer writes: the shortest round-trip text of a double
      char buf[64];
      const double d = std::ldexp(static_cast<double>(rng.next() >> 11), -static_cast<int>(below(80)));
      s.assign(buf, std::to_chars(buf, buf + sizeof buf, below(2) == 0 ? d : -d).ptr);
    }
    INFO(s);
    REQUIRE(same(s));
    ++checked;
  }
  CHECK(checked == 100000);
}

TEST_CASE("track reader: rows in any order and names in any case with CRLF and lines across its read blocks",
          "[track_io]") {
  // 60 objects x 120 frames (> 4 of the reader's 64 KiB blocks): every frame lists the objects in a
  // new order, in a mixed-case spelling, some unrecognized; the same frames written in canonical
  // form must read back equal.
  hifes::detail::Rng rng(5);
  const std::size_t no = 60, nf = 120;
  std::vector<std::string> names;
  for (std::size_t k = 0; k < no; ++k) names.push_back("obj-" + std::to_string(k));
  hifes::TrackSequence<double> expected(names);
  std::string text = "# hifes-track 1\r\n# place table -1 -1 0 1 1 1\r\ntime,object,recognized,x,y,z\r\n";
  for (std::size_t n = 0; n < nf; ++n) {
    std::vector<hifes::Observation<double>> obs(no);
    for (auto& o : obs) {
      if (rng.uniform() < 0.8)
        o = hifes::Observation<double>::seen(Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), 0.7));
    }
    const double t = 0.1 * static_cast<double>(n);
    expected.append_frame(t, obs);
    std::vector<std::size_t> order(no);
    for (std::size_t k = 0; k < no; ++k) order[k] = k;
    if (n > 0) rng.shuffle(order);  // the first frame defines the objects' order
    for (std::size_t k : order) {
      std::string name = names[k];
      if (rng.uniform() < 0.5) name[0] = 'O';
      text += hifes::format_number(t) + "," + name + ",";
      const auto& o = obs[k];
      text += o.recognized
                  ? "1," + hifes::format_number(o.position.x()) + "," + hifes::format_number(o.position.y()) +
                        "," + hifes::format_number(o.position.z())
                  : std::string("0,,,");
      text += "\r\n";
    }
  }
  REQUIRE(text.size() > 4 * 65536);
  expected.add_place("table", Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, 1, 1));
  const auto from_stream = parse(text);
  CHECK(from_stream == expected);
  // from a file, where the reader reserves room from the file's size
  const std::string path = std::string(HIFES_TEST_TMP) + "/shuffled.csv";
  {
    std::ofstream out(path, std::ios::binary);
    out << text;
  }
  CHECK(hifes::read_track_file(path) == expected);
  // an unknown object late in the file is still named with its line
  const std::string bad = text + "12.0,obj-0,0,,,\r\n12.0,nobody,0,,,\r\n";
  const std::string msg = parse_error(bad);
  CHECK_THAT(msg, Contains("unknown object 'nobody'"));
  CHECK_THAT(msg, Contains(":" + std::to_string(3 + no * nf + 2) + ":"));
}
