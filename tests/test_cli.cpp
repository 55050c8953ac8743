// SPDX-License-Identifier: BSD-3-Clause
// The `hifes` program's contracts: output, exit codes, messages.
#include "helpers.hpp"
#include "mini_json.hpp"
#include "mini_xml.hpp"

#include <hifes/motion/motion.hpp>

#include <sys/wait.h>
#include <unistd.h>
#include <array>
#include <cctype>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

namespace {

struct Run {
  int code = -1;
  std::string out, err;
};

Run run(const std::string& args, const std::string& stdin_text = "") {
  // Files of their own for every call: ctest runs test cases in parallel processes, and two of
  // them may run the same command.
  static int calls = 0;
  const std::string tmp =
      std::string(HIFES_TEST_TMP) + "/cli_" + std::to_string(::getpid()) + "_" + std::to_string(++calls);
  std::ofstream(tmp + ".in") << stdin_text;
  const std::string cmd =
      std::string(HIFES_CLI) + " " + args + " <" + tmp + ".in >" + tmp + ".out 2>" + tmp + ".err";
  const int status = std::system(cmd.c_str());
  Run r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  const auto slurp = [](const std::string& p) {
    std::ifstream in(p);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  r.out = slurp(tmp + ".out");
  r.err = slurp(tmp + ".err");
  for (const char* ext : {".in", ".out", ".err"}) std::filesystem::remove(tmp + ext);
  return r;
}

const std::string data = std::string(HIFES_SOURCE_DIR) + "/examples/data/";

}  // namespace

TEST_CASE("hifes observe --json prints exactly one JSON object", "[cli]") {
  const Run r = run("observe " + data + "t4.csv --json");
  REQUIRE(r.code == 0);
  CHECK(r.err.empty());
  const auto v = test::json::parse(r.out);
  REQUIRE(v.kind == test::json::Value::Object);
  CHECK(v.obj.size() == 9);  // the four of format 1, and format, relations, initial, dropped, warnings
  CHECK(v["format"].str == "hifes-observe-2");
  CHECK(v["objects"].arr.size() == 2);
  CHECK(v["goals"].arr.size() == 2);
  CHECK(v["goals"].arr[0].str == "(at orange-box shelf)");
  CHECK(v["goals"].arr[1].str == "(in red-penguin orange-box)");
  CHECK(v["usages"].arr[0].str == "(as-container orange-box)");
  CHECK(v["usages"].arr[1].str == "(as-storage orange-box)");
  bool box = false;
  double last = -1.0;
  for (const auto& e : v["events"].arr) {
    const std::string type = e["type"].str;
    CHECK((type == "start" || type == "stop" || type == "load" || type == "box"));
    CHECK(e["time"].kind == test::json::Value::Number);
    CHECK(e["time"].num >= last);
    last = e["time"].num;
    if (type == "box") {
      box = true;
      CHECK(e["object"].str == "red-penguin");
      CHECK(e["other"].str == "orange-box");
    } else if (type == "start" || type == "stop") {
      CHECK(e["other"].kind == test::json::Value::Null);
    }
  }
  CHECK(box);
}

TEST_CASE("hifes observe prints goals and usages for people", "[cli]") {
  const Run r = run("observe " + data + "t2.csv");
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Matchers::Contains("(on dish-orange dish-green)"));
  CHECK_THAT(r.out, Catch::Matchers::Contains("(as-tray? dish-green)"));
  const Run none = run("observe " + data + "t1.csv");
  CHECK_THAT(none.out, Catch::Matchers::Contains("(none)"));
}

TEST_CASE("hifes observe flags override the file's parameters", "[cli]") {
  // With a tiny d_near the stacked dishes are never Near: no put-on is learned.
  const Run r = run("observe " + data + "t2.csv --json --d-near 0.001");
  REQUIRE(r.code == 0);
  CHECK(test::json::parse(r.out)["usages"].arr.empty());
  const Run without = run("observe " + data + "t4.csv --json --without K5");
  CHECK(test::json::parse(without.out)["usages"].arr.size() != 2);
}

TEST_CASE("hifes exits 2 with the reader's message on bad input", "[cli][errors]") {
  const Run bad = run("observe -", "# hifes-track 1\ntime,object,recognized,x,y,z\n0,a,1,0,nan,0\n");
  CHECK(bad.code == 2);
  CHECK(bad.out.empty());
  CHECK_THAT(bad.err, Catch::Matchers::Contains("<stdin>:3:9:"));
  const Run missing = run("observe /nonexistent.csv");
  CHECK(missing.code == 2);
  CHECK_THAT(missing.err, Catch::Matchers::Contains("cannot open"));
  CHECK(run("observe " + data + "t1.csv --d-near abc").code == 2);
  CHECK(run("observe " + data + "t1.csv --d-near -1").code == 2);
  CHECK(run("observe " + data + "t1.csv --bogus").code == 2);
  CHECK(run("observe").code == 2);
  CHECK(run("frobnicate").code == 2);
  CHECK(run("").code == 2);
  CHECK(run("simulate t9").code == 2);
  CHECK(run("simulate t1 --seed -3").code == 2);
  CHECK(run("--help").code == 0);
}

TEST_CASE("hifes simulate writes a track that hifes observe reads", "[cli]") {
  const std::string out = std::string(HIFES_TEST_TMP) + "/sim_t3.csv";
  const Run r = run("simulate t3 --seed 5 --out " + out + " --truth");
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Matchers::Contains("(at red-penguin shelf)"));
  const auto seq = hifes::read_track_file(out);
  CHECK(seq.object_count() == 2);
  const Run same = run("simulate t3 --seed 5");
  std::ifstream in(out);
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(same.out == file);  // deterministic for a seed
  const Run states = run("states " + out);
  CHECK(states.code == 0);
  CHECK_THAT(states.out, Catch::Matchers::Contains("[K"));
}

TEST_CASE("hifes fk and ik: batch poses in the documented form, errors for bad lines", "[cli][ik]") {
  const Run fk = run("fk --arm right --tip grasp", "0 0 0 0 0 0 0 0\n0 -0.5 0.3 -1 0.2 0.05 0.3 1\n");
  REQUIRE(fk.code == 0);
  std::istringstream lines(fk.out);
  std::string first, second;
  std::getline(lines, first);
  std::getline(lines, second);
  double v[7];
  REQUIRE(std::sscanf(first.c_str(), "%lf %lf %lf %lf %lf %lf %lf", v, v + 1, v + 2, v + 3, v + 4, v + 5,
                      v + 6) == 7);
  CHECK_THAT(v[0], Catch::Matchers::WithinAbs(-0.01815, 1e-9));
  CHECK_THAT(v[2], Catch::Matchers::WithinAbs(-0.342054, 1e-9));
  CHECK(v[3] >= 0.0);
  CHECK_THAT(v[3] * v[3] + v[4] * v[4] + v[5] * v[5] + v[6] * v[6], Catch::Matchers::WithinAbs(1.0, 1e-9));
  const Run ik = run("ik --arm right --tip grasp", fk.out);
  REQUIRE(ik.code == 0);
  std::istringstream out(ik.out);
  for (std::string line; std::getline(out, line);) {
    CHECK(line.rfind("ok ", 0) == 0);
    std::istringstream f(line);
    std::string word;
    int fields = 0;
    while (f >> word) ++fields;
    CHECK(fields == 11);
  }
  const Run back = run("fk --arm right --tip grasp", [&] {
    std::string q, lines2;
    std::istringstream o(ik.out);
    for (std::string line; std::getline(o, line);) {
      std::istringstream f(line.substr(3));
      double x;
      for (int j = 0; j < 8 && f >> x; ++j) lines2 += (j ? " " : "") + std::to_string(x);
      lines2 += "\n";
    }
    return lines2;
  }());
  CHECK(back.code == 0);
  const Run far = run("ik --arm left --position-only", "2 0 0\n");
  CHECK(far.code == 0);
  CHECK(far.out.rfind("fail ", 0) == 0);                       // unreachable: fail, never a wrong ok
  CHECK(run("ik --arm left", "1 2 3 1 1 0 0\n").code == 2);    // not a unit quaternion
  CHECK(run("ik --arm left", "1 2 nan 1 0 0 0\n").code == 2);  // NaN
  CHECK_THAT(run("fk --arm left", "0 0 0\n").err,
             Catch::Matchers::Contains("<stdin>:1:1:") && Catch::Matchers::Contains("8 numbers"));
  CHECK(run("fk --arm up", "").code == 2);                      // unknown arm
  CHECK(run("fk --arm right", "0 0 0 0 0 0 0 5\n").code == 2);  // outside the limits
}

TEST_CASE("hifes reproduce --motion prints joint targets or says unreachable", "[cli][motion]") {
  const Run r = run("reproduce " + data + "t4.csv --motion");
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Matchers::Contains("(PUT-INTO-OBJ AERO RED-PENGUIN ARM ORANGE-BOX TABLE)"));
  CHECK_THAT(r.out, Catch::Matchers::Contains("pre-grasp") && Catch::Matchers::Contains("lift"));
  std::filesystem::remove_all(std::string(HIFES_TEST_TMP) + "/reproduce_out");
  const std::string out_dir = std::string(HIFES_TEST_TMP) + "/reproduce_out/new";  // made by --out
  const Run files = run("reproduce " + data + "t1.csv --out " + out_dir);
  REQUIRE(files.code == 0);
  const Run val =
      run("validate " + out_dir + "/domain.pddl " + out_dir + "/problem.pddl " + out_dir + "/plan.txt");
  CHECK(val.code == 0);
  CHECK(val.out == "valid\n");
  const Run plan = run("plan " + out_dir + "/domain.pddl " + out_dir + "/problem.pddl");
  CHECK(plan.code == 0);
  CHECK(plan.out == files.out);
  // With no plan (here the memory budget spent), the domain and the problem are written, and the
  // earlier run's plan.txt is gone: it was another problem's.
  const Run spent = run("reproduce " + data + "t2.csv --memory-limit 0.001 --out " + out_dir);
  CHECK(spent.code == 3);
  CHECK(spent.out.empty());
  CHECK_THAT(spent.err, Catch::Matchers::Contains("memory limit"));
  CHECK_FALSE(std::filesystem::exists(out_dir + "/plan.txt"));
  const Run again = run("plan " + out_dir + "/domain.pddl " + out_dir + "/problem.pddl");
  CHECK(again.code == 0);
  CHECK(again.out == run("reproduce " + data + "t2.csv").out);
  // A directory that cannot be made fails before anything is printed.
  const Run bad = run("reproduce " + data + "t1.csv --out " + data + "t1.csv/sub");
  CHECK(bad.code == 2);
  CHECK(bad.out.empty());
  CHECK_THAT(bad.err, Catch::Matchers::Contains("cannot create the directory"));
}

TEST_CASE("hifes reproduce --motion: the arm of every step and a base line where the base moves",
          "[cli][motion]") {
  const Run r = run("reproduce " + data + "t4.csv --motion");
  REQUIRE(r.code == 0);
  CHECK(r.err.empty());
  CHECK_THAT(r.out, Catch::Matchers::Contains("(HOLD AERO RED-PENGUIN ARM TABLE)  left arm"));
  CHECK_THAT(r.out,
             Catch::Matchers::Contains("(PUT-INTO-OBJ AERO RED-PENGUIN ARM ORANGE-BOX TABLE)  left arm"));
  CHECK_THAT(r.out, Catch::Matchers::Contains("  base ") && Catch::Matchers::Contains("pre-place") &&
                        Catch::Matchers::Contains("release"));
  CHECK(r.out.find("UNREACHABLE") == std::string::npos);
}

TEST_CASE("hifes reproduce --motion --json: every joint vector reaches its target by FK", "[cli][motion]") {
  for (const char* extra : {"", " --two-hands"}) {
    const Run r = run("reproduce " + data + "t1.csv --motion --json" + extra);
    REQUIRE(r.code == 0);
    const auto j = test::json::parse(r.out);
    CHECK(j["format"].str == "hifes-motion-1");
    CHECK(j["ok"].b);
    CHECK(j["unreachable"].num == 0);
    REQUIRE(j["joint_names"]["right"].arr.size() == 8);
    CHECK(j["joint_names"]["left"].arr[0].str == "l_shoulder_p_joint");
    int handled = 0;
    std::map<std::string, std::string> held;
    for (const auto& st : j["steps"].arr) {
      if (st["kind"].str == "move") {
        CHECK(st["arm"].kind == test::json::Value::Null);
        CHECK(st["waypoints"].arr.empty());
        continue;
      }
      ++handled;
      const std::string arm = st["arm"].str;
      if (st["kind"].str == "pick")
        held[st["object"].str] = arm;
      else
        CHECK(held[st["object"].str] == arm);
      const auto chain =
          hifes::aero_arm(arm == "right" ? hifes::Arm::Right : hifes::Arm::Left, hifes::Tip::Grasp);
      const auto& b = st["base"];
      hifes::BasePose base;
      base.x = b["x"].num, base.y = b["y"].num, base.yaw = b["yaw"].num, base.height = b["body_height"].num;
      CHECK(b["ankle_joint"].num == Approx(base.lifter()).margin(1e-12));
      CHECK(b["knee_joint"].num == Approx(-base.lifter()).margin(1e-12));
      REQUIRE(st["waypoints"].arr.size() == 3);
      for (const auto& w : st["waypoints"].arr) {
        CHECK(w["frame"].str == (arm == "right" ? "r_eef_grasp_link" : "l_eef_grasp_link"));
        Eigen::VectorXd q(8);
        REQUIRE(w["joints"].arr.size() == 8);
        for (int k = 0; k < 8; ++k) q[k] = w["joints"].arr[static_cast<std::size_t>(k)].num;
        CHECK(chain.within_limits(q));
        const auto pose = [](const test::json::Value& v) {
          const auto& p = v["position"].arr;
          const auto& qq = v["quaternion_wxyz"].arr;
          Eigen::Isometry3d T(Eigen::Quaterniond(qq[0].num, qq[1].num, qq[2].num, qq[3].num).normalized());
          T.translation() = Eigen::Vector3d(p[0].num, p[1].num, p[2].num);
          return T;
        };
        const Eigen::Isometry3d body = chain.forward(q), world = base.body() * body;
        CHECK((body.translation() - pose(w["body_link"]).translation()).norm() < 1e-5);
        CHECK((world.translation() - pose(w["world"]).translation()).norm() < 1e-5);
        CHECK(Eigen::AngleAxisd(world.linear().transpose() * pose(w["world"]).linear()).angle() < 1e-4);
        CHECK(w["position_error"].num < 1e-5);
        CHECK(w["rotation_error"].num < 1e-4);
      }
    }
    CHECK(handled == 4);
  }
  const Run bare = run("reproduce " + data + "t1.csv --json");
  CHECK(bare.code == 2);
  CHECK_THAT(bare.err, Catch::Matchers::Contains("--json with reproduce needs --motion"));
}

TEST_CASE("hifes reproduce --motion: an unreachable target is reported, and is exit 1 only with --strict",
          "[cli][motion]") {
  // A 2 m deep table: the dish is carried from a shelf to the table's middle, 1 m from every edge.
  const std::string file = std::string(HIFES_TEST_TMP) + "/deep_table.csv";
  {
    std::ofstream out(file);
    out << "# hifes-track 1\n# place deep 0.25 -1.0 0.65 2.25 1.0 0.95\n# place side 0.3 1.3 0.95 0.95 1.9 "
           "1.3\ntime,object,recognized,x,y,z\n";
    for (int f = 0; f <= 150; ++f) {
      const double t = f / 15.0, s = std::clamp((t - 2.0) / 5.0, 0.0, 1.0);
      out << t << ",dish,1," << 0.6 + 0.65 * s << ',' << 1.5 - 1.5 * s << ','
          << 1.01 - 0.3 * s + 0.15 * std::sin(3.14159 * s) << '\n';
      out << t << ",cup,1,0.6,1.75,1.04\n";
    }
  }
  const Run r = run("reproduce " + file + " --motion");
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Catch::Matchers::Contains("UNREACHABLE: too far inside deep"));
  CHECK_THAT(r.err, Catch::Matchers::Contains("cannot be reached by the arm"));
  const Run strict = run("reproduce " + file + " --motion --strict");
  CHECK(strict.code == 1);
  const Run json = run("reproduce " + file + " --motion --json");
  CHECK(json.code == 0);
  const auto j = test::json::parse(json.out);
  CHECK_FALSE(j["ok"].b);
  bool deep = false;
  for (const auto& st : j["steps"].arr) deep = deep || st["status"].str == "too-deep";
  CHECK(deep);
}

TEST_CASE("hifes observe --svg writes a well-formed timeline and still prints the goals", "[cli][timeline]") {
  const std::string svg = std::string(HIFES_TEST_TMP) + "/cli_t2.svg";
  std::remove(svg.c_str());
  const Run r = run("observe " + data + "t2.csv --svg " + svg);
  REQUIRE(r.code == 0);
  CHECK(r.out.find("(on dish-orange dish-green)") != std::string::npos);
  std::ifstream in(svg);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(test::xml::check(text).empty());
  CHECK(text.find("Hi-Fes timeline: t2.csv") != std::string::npos);
  const Run bad = run("observe " + data + "t2.csv --svg /nonexistent-dir/x.svg");
  CHECK(bad.code == 2);
  CHECK(bad.err.find("/nonexistent-dir/x.svg") != std::string::npos);
  CHECK(bad.out.empty());
}

TEST_CASE("hifes observe --explain prints the evidence, and --explain with --json is refused",
          "[cli][explain]") {
  const Run r = run("observe " + data + "t4.csv --explain");
  REQUIRE(r.code == 0);
  CHECK(r.out.find("(in red-penguin orange-box)\n  BOX (Eq. 3): red-penguin stops at frame") !=
        std::string::npos);
  const Run both = run("observe " + data + "t4.csv --explain --json");
  CHECK(both.code == 2);
  CHECK(both.err.find("--json and --explain") != std::string::npos);
}

TEST_CASE("hifes render then hifes track: frames from pixels to the goals", "[cli][perception]") {
  const std::string dir = std::string(HIFES_TEST_TMP) + "/cli_render_t2";
  std::filesystem::remove_all(dir);
  const Run r = run("render t2 " + dir + " --seed 4");
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("frames of 320 x 240"));
  for (const char* f : {"camera.txt", "objects.txt", "frames.txt", "truth.txt", "000000.ppm", "000000.pgm"})
    CHECK(std::filesystem::exists(dir + "/" + f));
  const Run t = run("track " + dir + " --out " + dir + "/track.csv --svg " + dir + "/det.svg --frame 3");
  REQUIRE(t.code == 0);
  std::ifstream svg(dir + "/det.svg");
  const std::string svg_text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
  CHECK(test::xml::check(svg_text).empty());
  CHECK_THAT(svg_text, Catch::Contains("dish-orange: "));
  const Run o = run("observe " + dir + "/track.csv --json");
  REQUIRE(o.code == 0);
  const auto v = test::json::parse(o.out);
  REQUIRE(v["goals"].arr.size() == 2);
  CHECK(v["goals"].arr[0].str == "(at dish-green shelf)");
  CHECK(v["goals"].arr[1].str == "(on dish-orange dish-green)");
  CHECK(v["usages"].arr[0].str == "(as-mat dish-green)");
  CHECK(v["usages"].arr[1].str == "(as-tray dish-green)");
}

TEST_CASE("a usage error names the command and the value it refuses", "[cli][errors]") {
  for (const std::string command : {"fk", "ik", "observe", "simulate t1"}) {
    INFO(command);
    const Run r = run(command + " --bogus");
    CHECK(r.code == 2);
    CHECK_THAT(r.err,
               Catch::Contains("unknown option '--bogus' for " + command.substr(0, command.find(' '))));
  }
  const Run r = run("track " + std::string(HIFES_TEST_TMP) + " --svg x.svg --frame -1");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("expected a frame index >= 0 after --frame, got -1"));
}

TEST_CASE("hifes render and track refuse bad arguments and directories", "[cli][perception][errors]") {
  Run r = run("render t2 " + std::string(HIFES_TEST_TMP) + "/x --size 20");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("expected --size WxH with whole numbers in 16..4096, got '20'"));
  r = run("render t9 " + std::string(HIFES_TEST_TMP) + "/x");
  CHECK(r.code == 2);
  r = run("track /nonexistent/frames");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("/nonexistent/frames: is not a frame directory (no such directory)"));
  r = run("track " + std::string(HIFES_TEST_TMP) + " --frame 2");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("--frame picks the frame for --svg"));
  const std::string dir = std::string(HIFES_TEST_TMP) + "/cli_bad_frames";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/camera.txt")
      << "width 4\nheight 3\nfx 2\nfy 2\ncx 1\ncy 1\nposition 0 0 0\norientation 1 0 0 0\n";
  std::ofstream(dir + "/objects.txt") << "object a hue 0 10 sat 0.5 1 val 0.2 1 points 1 extent 0 1 area 0\n";
  std::ofstream(dir + "/frames.txt") << "0.1 a.ppm a.pgm\n0.05 b.ppm b.pgm\n";
  r = run("track " + dir);
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("frames.txt:2:1: time 0.05 does not come after"));
}

TEST_CASE("hifes observe --paper and --without EXTENSION switch the departures from the paper",
          "[cli][fidelity]") {
  const Run def = run("observe " + data + "t2.csv");
  REQUIRE(def.code == 0);
  CHECK(def.out.find("put into") == std::string::npos);
  // The paper's K1 reads the orange dish missed for a frame beside the green one as a hiding.
  const Run paper = run("observe " + data + "t2.csv --paper");
  REQUIRE(paper.code == 0);
  CHECK(paper.out.find("dish-orange put into dish-green") != std::string::npos);
  CHECK(paper.out.find("(as-storage? dish-green)") != std::string::npos);
  // The same from switching off just the two readings that prevent it.
  const Run two = run("observe " + data + "t2.csv --without k1-missed,k1-swap");
  CHECK(two.code == 0);
  CHECK(two.out.find("dish-orange put into dish-green") != std::string::npos);
  // --without after --paper switches off further; unknown names are refused with the list.
  CHECK(run("observe " + data + "t2.csv --paper --without K5").code == 0);
  const Run bad = run("observe " + data + "t2.csv --without k1-brige");
  CHECK(bad.code == 2);
  CHECK(bad.err.find("k1-bridge") != std::string::npos);
  CHECK(bad.err.find("'k1-brige'") != std::string::npos);
}

TEST_CASE("hifes observe --json carries relations, initial facts, drops and warnings for every shipped track",
          "[cli][json]") {
  for (const char* f : {"t1.csv", "t2.csv", "t3.csv", "t4.csv"}) {
    INFO(f);
    const Run r = run("observe " + data + f + " --json");
    REQUIRE(r.code == 0);
    const auto v = test::json::parse(r.out);
    REQUIRE(v.kind == test::json::Value::Object);
    for (const char* key :
         {"format", "objects", "events", "goals", "usages", "relations", "initial", "dropped", "warnings"}) {
      CHECK(v.obj.count(key) == 1);
    }
    CHECK(v["format"].str == "hifes-observe-2");
    CHECK(v["warnings"].arr.empty());
    CHECK(v["initial"].arr.empty());
    std::size_t holding = 0;
    for (const auto& rel : v["relations"].arr) {
      CHECK((rel["kind"].str == "on" || rel["kind"].str == "in"));
      CHECK(rel["start"].kind == test::json::Value::Number);
      CHECK((rel["end"].kind == test::json::Value::Null) ==
            (rel["holding"].kind == test::json::Value::Bool && rel["holding"].b));
      holding += rel["end"].kind == test::json::Value::Null;
      for (const char* key : {"object", "other", "covered", "transient", "initial"})
        CHECK(rel.obj.count(key) == 1);
    }
    // every on/in goal is a relation holding at the end
    std::size_t relational = 0;
    for (const auto& g : v["goals"].arr) relational += g.str.rfind("(at ", 0) != 0;
    CHECK(holding == relational);
    for (const auto& d : v["dropped"].arr) {
      CHECK(d["frame"].kind == test::json::Value::Number);
      CHECK(d["rule"].kind == test::json::Value::String);
    }
  }
}

TEST_CASE("hifes observe --strict refuses a track in milliseconds, --why says why a fact was not learned",
          "[cli][warnings]") {
  const std::string dir = std::string(HIFES_TEST_TMP) + "/strict";
  std::filesystem::create_directories(dir);
  {
    std::ifstream in(data + "t2.csv");
    std::ofstream out(dir + "/ms.csv");
    std::string line;
    while (std::getline(in, line)) {
      if (!line.empty() && std::isdigit(static_cast<unsigned char>(line[0]))) {
        const auto comma = line.find(',');
        line = hifes::detail::format_number(std::stod(line.substr(0, comma)) * 1000.0) + line.substr(comma);
      }
      out << line << '\n';
    }
  }
  const Run warn = run("observe " + dir + "/ms.csv");
  CHECK(warn.code == 0);
  CHECK_THAT(warn.out, Catch::Matchers::Contains("times look like milliseconds"));
  const Run strict = run("observe " + dir + "/ms.csv --strict");
  CHECK(strict.code == 2);
  CHECK_THAT(strict.err, Catch::Matchers::Contains("strict: the median frame period"));
  CHECK(run("observe " + data + "t2.csv --strict").code == 0);
  const Run why = run("observe " + data + "t2.csv --why \"(in dish-orange dish-green)\"");
  CHECK(why.code == 0);
  CHECK_THAT(why.out, Catch::Matchers::Contains("was not learned"));
  CHECK_THAT(run("observe " + data + "t2.csv --why \"(on dish-orange dish-green)\"").out,
             Catch::Matchers::Contains("holds"));
  CHECK(run("observe " + data + "t2.csv --why \"(on dish-orange nobody)\"").code == 2);
}

TEST_CASE(
    "hifes plan and validate: exit 1 for no plan or an invalid plan, 3 for a spent budget or a refused "
    "grounding",
    "[cli][planner]") {
  using Catch::Matchers::Contains;
  using Catch::Matchers::StartsWith;
  const std::string dir = std::string(HIFES_TEST_TMP) + "/plan_exit";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/toggles.pddl") << "(define (domain toggles) (:requirements :strips :typing) (:types "
                                          "toggle) (:predicates (on ?t - toggle) (off ?t - toggle))\n"
                                          "  (:action flip-on :parameters (?t - toggle) :precondition (and "
                                          "(off ?t)) :effect (and (on ?t) (not (off ?t))))\n"
                                          "  (:action flip-off :parameters (?t - toggle) :precondition (and "
                                          "(on ?t)) :effect (and (off ?t) (not (on ?t)))))\n";
  std::ofstream(dir + "/both.pddl")
      << "(define (problem p) (:domain toggles) (:objects a b - toggle) (:init (off a) (off b))\n"
         "  (:goal (and (on a) (off a))))\n";
  std::ofstream(dir + "/one.pddl")
      << "(define (problem p) (:domain toggles) (:objects a b - toggle) (:init (off a) (off b))\n"
         "  (:goal (and (on a) (on b))))\n";
  std::ofstream(dir + "/wrong-plan.txt") << "(flip-on a)\n";
  std::ofstream(dir + "/right-plan.txt") << "(flip-on b)\n(flip-on a)\n";
  const Run none = run("plan " + dir + "/toggles.pddl " + dir + "/both.pddl");
  CHECK(none.code == 1);
  CHECK_THAT(none.err, Contains("no plan exists: the goal (off a) and (on a) can never hold together"));
  CHECK(none.out.empty());
  const Run ok = run("plan " + dir + "/toggles.pddl " + dir + "/one.pddl");
  CHECK(ok.code == 0);
  CHECK((ok.out == "(FLIP-ON A)\n(FLIP-ON B)\n" || ok.out == "(FLIP-ON B)\n(FLIP-ON A)\n"));
  const Run invalid =
      run("validate " + dir + "/toggles.pddl " + dir + "/one.pddl " + dir + "/wrong-plan.txt");
  CHECK(invalid.code == 1);
  CHECK_THAT(invalid.out, StartsWith("invalid: the goal (on b) is false after the plan"));
  CHECK(run("validate " + dir + "/toggles.pddl " + dir + "/one.pddl " + dir + "/right-plan.txt").code == 0);
  // The budget: no time at all is exit 3 (a limit reached) with what was proved.
  const Run spent = run("plan " + dir + "/toggles.pddl " + dir + "/one.pddl --time-limit 0.000000001");
  CHECK(spent.code == 3);
  CHECK_THAT(spent.err, Contains("the search stopped at its time limit") &&
                            Contains("every plan has at least 2 actions"));
  for (const char* bad : {"--time-limit 0", "--time-limit -3", "--memory-limit nan", "--memory-limit"}) {
    INFO(bad);
    const Run r = run("plan " + dir + "/toggles.pddl " + dir + "/one.pddl " + bad);
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Contains(std::string(bad).substr(0, 12)));
  }
  // A grounding too large, at the action's place in the domain file.
  std::string params, objects;
  for (int i = 0; i < 8; ++i) params += " ?x" + std::to_string(i);
  for (int i = 0; i < 20; ++i) objects += " o" + std::to_string(i);
  std::ofstream(dir + "/eight.pddl")
      << "(define (domain d) (:requirements :strips :typing) (:types obj)\n"
         "  (:predicates (p ?a - obj) (link ?a - obj ?b - obj) (done))\n"
         "  (:action a :parameters (" +
             params + " - obj) :precondition (and (link ?x7 ?x7)) :effect (and (done))))\n";
  std::ofstream(dir + "/eight-problem.pddl") << "(define (problem x) (:domain d) (:objects" + objects +
                                                    " - obj) (:init (link o0 o1)) (:goal (and (done))))\n";
  const Run big = run("plan " + dir + "/eight.pddl " + dir + "/eight-problem.pddl");
  CHECK(big.code == 3);
  CHECK_THAT(big.err, StartsWith(dir + "/eight.pddl:3:3: expected at most") &&
                          Contains("GroundingLimits::max_bindings"));
}

TEST_CASE(
    "every command on a directory, /dev/zero and an empty file: exit 2 naming the input, never an internal "
    "error, and endless standard input is exit 3",
    "[cli][errors][hostile]") {
  using Catch::Matchers::Contains;
  const std::string dir = std::string(HIFES_TEST_TMP) + "/hostile";
  std::filesystem::create_directories(dir + "/a-directory");
  std::ofstream(dir + "/empty.txt").close();
  const std::string d = dir + "/a-directory", z = "/dev/zero", e = dir + "/empty.txt";
  // The command with the input in each place a file is read; the message must name the input.
  const std::vector<std::string> commands = {"observe X",
                                             "states X",
                                             "reproduce X",
                                             "plan X X",
                                             "validate X X X",
                                             "simulate X",
                                             "render X " + dir + "/frames",
                                             "track X"};
  for (const auto& input : {d, z, e}) {
    for (auto cmd : commands) {
      // Past each replacement: the input's own path may hold an X (mktemp's names do).
      for (std::size_t at = 0; (at = cmd.find('X', at)) != std::string::npos; at += input.size())
        cmd.replace(at, 1, input);
      INFO(cmd);
      const Run r = run(cmd);
      CHECK(r.code == 2);
      CHECK_THAT(r.err, Contains(input));
      CHECK_THAT(r.err, !Contains("internal error"));
    }
  }
  // Standard input with no line end (fk, ik): refused at the first line's limit (exit 3), not read forever.
  for (const char* cmd : {"fk --arm right", "ik --arm right"}) {
    INFO(cmd);
    const std::string tmp = dir + "/zero-out";
    const int status = std::system(
        (std::string(HIFES_CLI) + " " + cmd + " < /dev/zero > " + tmp + " 2> " + tmp + ".err").c_str());
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 3);
    std::ifstream err(tmp + ".err");
    const std::string text((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
    CHECK_THAT(text, Contains("<stdin>:1:4097: expected a line of at most 4096 bytes"));
  }
  // CRLF line ends on standard input are line ends.
  const Run crlf = run("fk --arm right", "0 0 0 0 0 0 0 0\r\n0 0 0 0 0 0 0 0\r\n");
  CHECK(crlf.code == 0);
  CHECK(std::count(crlf.out.begin(), crlf.out.end(), '\n') == 2);
}

TEST_CASE(
    "output that cannot be written is exit 2: standard output on /dev/full, reproduce --out into a file",
    "[cli][errors][hostile]") {
  using Catch::Matchers::Contains;
  const std::string dir = std::string(HIFES_TEST_TMP) + "/full";
  std::filesystem::create_directories(dir);
  for (const std::string& cmd :
       {"observe " + data + "t1.csv", "observe " + data + "t1.csv --json", std::string("simulate t1"),
        "reproduce " + data + "t2.csv", "states " + data + "t1.csv"}) {
    INFO(cmd);
    const int status =
        std::system((std::string(HIFES_CLI) + " " + cmd + " > /dev/full 2> " + dir + "/err").c_str());
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 2);
    std::ifstream err(dir + "/err");
    const std::string text((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
    CHECK_THAT(text, Contains("cannot write standard output"));
  }
  // --out names a file, not a directory: refused before anything is printed.
  std::ofstream(dir + "/not-a-dir").close();
  const Run r = run("reproduce " + data + "t2.csv --out " + dir + "/not-a-dir");
  CHECK(r.code == 2);
  CHECK(r.out.empty());
}

TEST_CASE("hifes's own PDDL names never clash with the track's: objects named aero, arm, left-arm",
          "[cli][planner][hostile]") {
  using Catch::Matchers::Contains;
  const std::string dir = std::string(HIFES_TEST_TMP) + "/names";
  std::filesystem::create_directories(dir);
  // T2 with its dishes renamed to hifes's own symbols.
  std::ifstream in(data + "t2.csv");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto rename = [&](const std::string& from, const std::string& to) {
    for (std::size_t at = 0; (at = text.find(from, at)) != std::string::npos; at += to.size())
      text.replace(at, from.size(), to);
  };
  rename("dish-orange", "aero");
  rename("dish-green", "left-arm");
  std::ofstream(dir + "/t2-renamed.csv") << text;
  for (const char* hands : {"", " --two-hands"}) {
    INFO(hands);
    const Run r = run("reproduce " + dir + "/t2-renamed.csv" + hands);
    CHECK(r.code == 0);
    CHECK_THAT(r.out, Contains("(HOLD AERO-1 AERO "));
    CHECK_THAT(r.out, Contains("(PLACE-ON-OBJ AERO-1 AERO "));
  }
  const Run m = run("reproduce " + dir + "/t2-renamed.csv --two-hands --motion");
  CHECK(m.code == 0);
  CHECK_THAT(m.out, Contains("left arm") || Contains("right arm"));
  // A place named like an object is refused where the object first appears, naming the place's line.
  rename("aero", "table");
  std::ofstream(dir + "/t2-clash.csv") << text;
  const Run c = run("observe " + dir + "/t2-clash.csv");
  CHECK(c.code == 2);
  CHECK_THAT(c.err,
             Contains("t2-clash.csv:") &&
                 Contains("expected an object name that no place has, found 'table', the place of line"));
}

TEST_CASE("hifes observe - --follow prints an event while its input is still open", "[cli][observer]") {
  // Live: a tracker's pipe that stays open. The rows up to the frame at which the first line
  // (an event, a relation, a usage or the goals so far) is certain are written and the pipe left
  // open: that line must come out before anything more is written (not when the input ends, nor
  // when a buffer fills).
  const Run whole = run("observe " + data + "t4.csv --follow");
  REQUIRE(whole.code == 0);
  const std::string first_line = whole.out.substr(0, whole.out.find('\n') + 1);
  const auto first = test::json::parse(first_line);
  REQUIRE(first["certain_time"].kind == test::json::Value::Number);
  const double certain = first["certain_time"].num;
  std::ifstream in(data + "t4.csv");
  std::string before, after;
  for (std::string l; std::getline(in, l);) {
    const bool row = !l.empty() && std::isdigit(static_cast<unsigned char>(l[0])) != 0;
    (row && std::stod(l) > certain && before.size() > 0 ? after : before) += l + "\n";
  }
  REQUIRE_FALSE(after.empty());
  const std::string out = std::string(HIFES_TEST_TMP) + "/follow_live_" + std::to_string(::getpid()) + ".out";
  (void)std::signal(SIGPIPE, SIG_IGN);  // a program that died early fails the checks below
  std::FILE* pipe = ::popen((std::string(HIFES_CLI) + " observe - --follow >" + out).c_str(), "w");
  REQUIRE(pipe != nullptr);
  std::fwrite(before.data(), 1, before.size(), pipe);
  std::fflush(pipe);
  const auto slurp = [&] {
    std::ifstream o(out);
    return std::string((std::istreambuf_iterator<char>(o)), std::istreambuf_iterator<char>());
  };
  std::string got;  // waits up to a minute for the first line (a loaded machine)
  for (int i = 0; i < 3000 && got.find('\n') == std::string::npos; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    got = slurp();
  }
  CHECK(got.substr(0, got.find('\n') + 1) == first_line);
  std::fwrite(after.data(), 1, after.size(), pipe);
  const int status = ::pclose(pipe);
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  CHECK(slurp() == whole.out);  // the rest as from the file
  std::filesystem::remove(out);
}

TEST_CASE("hifes observe --follow prints each event as a JSON line, then the result", "[cli][observer]") {
  std::ifstream in(data + "t4.csv");
  const std::string track((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const Run r = run("observe - --follow --json", track);
  REQUIRE(r.code == 0);
  CHECK(r.err.empty());
  std::vector<std::string> lines;
  std::istringstream ss(r.out);
  for (std::string l; std::getline(ss, l);) lines.push_back(l);
  REQUIRE(lines.size() >= 2);
  // The last line is what observe --json prints; every line before it is one certain event,
  // relation (begun, ended), usage or goal.
  CHECK(lines.back() + "\n" == run("observe " + data + "t4.csv --json").out);
  const auto whole = test::json::parse(lines.back());
  std::size_t events = 0, begun = 0, ended = 0, usages = 0;
  bool box = false, early_in = false;
  std::string last_goals;
  for (std::size_t i = 0; i + 1 < lines.size(); ++i) {
    const auto e = test::json::parse(lines[i]);
    INFO(lines[i]);
    CHECK(e["certain_time"].num <= 11.0);
    const std::string format = e["format"].str;
    if (format == "hifes-event-1") {
      ++events;
      CHECK(e["certain_frame"].num >= e["frame"].num);
      CHECK(e["certain_time"].num >= e["time"].num);
      if (e["type"].str == "box") {
        box = true;
        CHECK(e["object"].str == "red-penguin");
        CHECK(e["other"].str == "orange-box");
        CHECK(e["certain_time"].num < 10.0);  // reported while the box is carried, not at the end
      }
    } else if (format == "hifes-relation-1") {
      CHECK(e["relation"].str == "in");
      CHECK(e["object"].str == "red-penguin");
      CHECK(e["carrier"].str == "orange-box");
      CHECK(e["end_frame"].kind == test::json::Value::Null);  // it holds to the end
      if (e["change"].str == "begins") {
        ++begun;
        CHECK(e["certain_time"].num < 10.0);
      } else {
        ++ended;
        CHECK(e["change"].str == "ends");
      }
    } else if (format == "hifes-usage-1") {
      ++usages;
      CHECK(e["object"].str == "orange-box");
    } else {
      REQUIRE(format == "hifes-goals-1");
      std::string g;
      for (const auto& x : e["goals"].arr) g += x.str + " ";
      early_in = early_in ||
                 (g.find("(in red-penguin orange-box)") != std::string::npos && e["certain_time"].num < 10.0);
      last_goals = g;
    }
  }
  CHECK(events == whole["events"].arr.size());
  CHECK(begun == 1);
  CHECK(ended == 1);
  CHECK(usages == 2);  // as-storage, then as-container
  CHECK(box);
  CHECK(early_in);  // the goal so far shows the penguin in the box while the demonstration goes on
  CHECK(last_goals == "(at orange-box shelf) (in red-penguin orange-box) ");
  // A file is followed the same way; without --json the result is the text report.
  const Run text = run("observe " + data + "t4.csv --follow");
  CHECK(text.code == 0);
  CHECK(text.out.find("(in red-penguin orange-box)") != std::string::npos);
  // Errors: located as without --follow; a row for a frame that already has every object's row.
  const Run late = run("observe - --follow",
                       "# hifes-track 1\ntime,object,recognized,x,y,z\n0,a,1,0,0,0\n0,b,1,1,0,0\n"
                       "0.1,a,1,0,0,0\n0.1,b,1,1,0,0\n0.1,a,1,0,0,0\n");
  CHECK(late.code == 2);
  CHECK(late.err.find("<stdin>:7:1:") != std::string::npos);
  CHECK(run("observe - --follow", "# hifes-track 1\ntime,object,recognized,x,y,z\n").code == 2);
  CHECK(run("observe " + data + "t4.csv --follow --explain").code == 2);
}
