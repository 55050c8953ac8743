// SPDX-License-Identifier: BSD-3-Clause
// The paper's results (Sec. V-B) on generated T1-T4, the K1..K5 ablation, and demonstrations
// with three and four objects.
#include "hand_tracks.hpp"
#include "helpers.hpp"
#include "scenarios.hpp"

#include <hifes/report/states.hpp>
#include <hifes/report/write.hpp>
#include <hifes/sim/paper_tasks.hpp>

#include <sstream>

using Facts = std::vector<std::string>;

namespace {

struct Learned {
  Facts goals, usages;
};

Learned observe(const hifes::sim::Script& script, std::uint64_t seed, hifes::KnowledgeSwitches rules = {}) {
  const auto demo = hifes::sim::generate(script, seed);
  hifes::ObserveOptions opt;
  opt.params = hifes::parameters_for(demo.track);
  opt.rules = rules;
  const auto r = hifes::observe(demo.track, opt);
  return {r.goal_strings(), r.usage_strings()};
}

// The paper's Sec. V-B results, as facts.
const Facts t1_goals{"(at dish-green shelf)", "(at dish-orange shelf)"};
const Facts t2_goals{"(at dish-green shelf)", "(on dish-orange dish-green)"};
const Facts t2_usages{"(as-mat dish-green)", "(as-tray dish-green)"};
const Facts t3_goals{"(at orange-box shelf)", "(at red-penguin shelf)"};
const Facts t4_goals{"(at orange-box shelf)", "(in red-penguin orange-box)"};
const Facts t4_usages{"(as-container orange-box)", "(as-storage orange-box)"};

void check_task(int task, const Facts& goals, const Facts& usages) {
  hifes::sim::PaperTaskOptions opt;  // frame-outs of 1.5-2 s and random drop-outs (2 %, bursts)
  const auto script = hifes::sim::paper_task(task, opt);
  REQUIRE_FALSE(script.tracker.frame_outs.empty());
  REQUIRE(script.tracker.dropout > 0.0);
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const auto demo = hifes::sim::generate(script, seed);
    const auto r = hifes::observe(demo.track);
    INFO("T" << task << " seed " << seed << ": " << test::join(r.goal_strings()) << " | "
             << test::join(r.usage_strings()));
    CHECK(r.goal_strings() == goals);
    CHECK(r.usage_strings() == usages);
    CHECK(demo.truth.goals == goals);  // the generator agrees with the paper
    CHECK(demo.truth.usages == usages);
  }
}

}  // namespace

TEST_CASE("T1: both dishes at the shelf, no usage (50 seeds)", "[observe][paper]") {
  check_task(1, t1_goals, {});
}
TEST_CASE("T2: orange on green, green at the shelf, as-mat? and as-tray? of green (50 seeds)",
          "[observe][paper]") {
  check_task(2, t2_goals, t2_usages);
}
TEST_CASE("T3: the penguin and the box at the shelf (50 seeds)", "[observe][paper]") {
  check_task(3, t3_goals, {});
}
TEST_CASE("T4: penguin in the box, box at the shelf, as-storage? and as-container? (50 seeds)",
          "[observe][paper]") {
  check_task(4, t4_goals, t4_usages);
}

TEST_CASE("the shipped example tracks give the paper's results", "[observe][paper]") {
  const std::string dir = std::string(HIFES_SOURCE_DIR) + "/examples/data/";
  const std::pair<const char*, Learned> expect[] = {{"t1.csv", {t1_goals, {}}},
                                                    {"t2.csv", {t2_goals, t2_usages}},
                                                    {"t3.csv", {t3_goals, {}}},
                                                    {"t4.csv", {t4_goals, t4_usages}}};
  for (const auto& [file, out] : expect) {
    INFO(file);
    const auto seq = hifes::read_track_file(dir + file);
    const auto r = hifes::observe(seq, {hifes::parameters_for(seq), {}});
    CHECK(r.goal_strings() == out.goals);
    CHECK(r.usage_strings() == out.usages);
  }
}

TEST_CASE("ablation: each of K1..K5 off gives a wrong goal or usage, on gives the right one",
          "[observe][ablation]") {
  struct Case {
    int rule;
    hifes::sim::Script script;
    Facts goals, usages;
  };
  const Case cases[] = {
      {1, hifes::sim::paper_task(2), t2_goals, t2_usages},  // without K1 the green dish is never hidden
      {2, hifes::sim::paper_task(2), t2_goals, t2_usages},  // without K2 the frame-out ends the hiding
      {3, hifes::sim::paper_task(4), t4_goals, t4_usages},  // without K3 no Near at the stop: no BOX
      {4, test::t4_carried_unseen(), t4_goals, t4_usages},  // without K4 the unseen carry is no carry
      {5, hifes::sim::paper_task(4), t4_goals, t4_usages},  // without K5 the penguin never stops
  };
  for (const auto& c : cases) {
    hifes::KnowledgeSwitches off;
    (c.rule == 1   ? off.k1
     : c.rule == 2 ? off.k2
     : c.rule == 3 ? off.k3
     : c.rule == 4 ? off.k4
                   : off.k5) = false;
    for (std::uint64_t seed = 0; seed < 10; ++seed) {
      INFO("K" << c.rule << " seed " << seed);
      const auto with = observe(c.script, seed);
      CHECK(with.goals == c.goals);
      CHECK(with.usages == c.usages);
      const auto without = observe(c.script, seed, off);
      CHECK((without.goals != c.goals || without.usages != c.usages));
    }
  }
}

namespace {
/// Every seed correct without drop-outs, and at least `min_ok` of 100 with the default 2 %:
/// a drop-out of the very frames where an object vanishes breaks assumption A2 (docs/algorithm.md).
void check_scenario(hifes::sim::Script (*make)(const hifes::sim::PaperTaskOptions&), const Facts& goals,
                    const Facts& usages, int min_ok) {
  hifes::sim::PaperTaskOptions clean;
  clean.dropout = 0.0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const auto o = observe(make(clean), seed);
    INFO("no drop-outs, seed " << seed << ": " << test::join(o.goals) << " | " << test::join(o.usages));
    CHECK(o.goals == goals);
    CHECK(o.usages == usages);
  }
  int ok = 0;
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    const auto o = observe(make({}), seed);
    ok += o.goals == goals && o.usages == usages;
  }
  CHECK(ok >= min_ok);
}
}  // namespace

TEST_CASE("a stack of three dishes carried to the shelf", "[observe][n-objects]") {
  check_scenario(test::stack_of_three, {"(at dish-a shelf)", "(on dish-b dish-a)", "(on dish-c dish-b)"},
                 {"(as-mat dish-a)", "(as-mat dish-b)", "(as-tray dish-a)", "(as-tray dish-b)"}, 97);
}

TEST_CASE("a box and a second carrier used in one demonstration", "[observe][n-objects]") {
  check_scenario(
      test::two_carriers,
      {"(at dish-green shelf)", "(at orange-box shelf)", "(in red-penguin orange-box)",
       "(on dish-orange dish-green)"},
      {"(as-container orange-box)", "(as-mat dish-green)", "(as-storage orange-box)", "(as-tray dish-green)"},
      96);
}

TEST_CASE("an object that passes close to another is not put on it", "[observe][n-objects]") {
  check_scenario(test::passing_by, {"(at dish table)", "(at toy shelf)"}, {}, 100);
}

TEST_CASE("an object put into a box and taken out again", "[observe][n-objects]") {
  check_scenario(test::into_and_out, {"(at orange-box table)", "(at red-penguin shelf)"},
                 {"(as-storage orange-box)"}, 100);
}

TEST_CASE("observe refuses empty sequences and bad parameters from the file", "[observe][errors]") {
  test::Seq empty({"a"});
  CHECK_THROWS_AS(hifes::observe(empty), hifes::InvalidArgument);
  // The reader refuses them where they are written (test_limits.cpp); a sequence built in code
  // with a bad parameter is refused by parameters_for().
  CHECK_THROWS_AS(
      test::parse("# hifes-track 1\n# param d_nearr 0.2\ntime,object,recognized,x,y,z\n0,a,1,0,0,0\n"),
      hifes::ParseError);
  auto seq = test::parse("# hifes-track 1\ntime,object,recognized,x,y,z\n0,a,1,0,0,0\n");
  seq.set_param("d_nearr", 0.2);
  CHECK_THROWS_AS(hifes::parameters_for(seq), hifes::InvalidArgument);
  seq = test::parse("# hifes-track 1\ntime,object,recognized,x,y,z\n0,a,1,0,0,0\n");
  seq.set_param("v_thr", -1.0);
  CHECK_THROWS_AS(hifes::parameters_for(seq), hifes::InvalidArgument);
}

namespace {
// Everything a user reads of a result, as text: JSON, the explanation, the state table.
std::string report_of(const hifes::ObserveResult& r) {
  std::ostringstream out;
  hifes::write_json(out, r);
  hifes::write_explanation(out, r);
  hifes::write_state_table(out, r);
  return out.str();
}
}  // namespace

TEST_CASE("storing only the pairs that come within d_near gives the result of storing every pair",
          "[observe][n-objects][storage]") {
  // Every generated scenario kind with drop-outs and frame-outs, the hand-written scenes, a long
  // session of 12 objects, and the shipped tracks; with the gate on and off.
  std::vector<std::pair<std::string, test::Seq>> tracks;
  hifes::sim::PaperTaskOptions po;  // frame-outs and drop-outs
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    for (int t = 1; t <= 4; ++t)
      tracks.emplace_back("T" + std::to_string(t),
                          hifes::sim::generate(hifes::sim::paper_task(t, po), seed).track);
    for (auto make : {test::stack_of_three, test::two_carriers, test::passing_by, test::into_and_out,
                      test::t4_carried_unseen})
      tracks.emplace_back("scenario", hifes::sim::generate(make(po), seed).track);
  }
  for (auto bring : {test::Bring::On, test::Bring::Over, test::Bring::Into}) {
    for (int drop : {0, 4}) {
      test::HandScene sc;
      sc.bring = bring;
      sc.dropped = drop;
      sc.visible_fraction = bring == test::Bring::Into;
      tracks.emplace_back("hand", test::hand_track(sc));
    }
  }
  tracks.emplace_back("long session", hifes::sim::generate(test::long_session(12, 60.0), 3).track);
  for (const char* f : {"t1.csv", "t2.csv", "t3.csv", "t4.csv"})
    tracks.emplace_back(f, hifes::read_track_file(std::string(HIFES_SOURCE_DIR) + "/examples/data/" + f));
  std::size_t stored = 0, all = 0;
  for (const auto& [name, seq] : tracks) {
    for (bool gate : {true, false}) {
      INFO(name << ", gate " << gate);
      hifes::ObserveOptions sparse;
      sparse.gate = gate;
      hifes::ObserveOptions dense = sparse;
      dense.pair_storage = hifes::PairStorage::All;
      const auto a = hifes::observe(seq, sparse), b = hifes::observe(seq, dense);
      CHECK(b.state.states.stored_pair_count() == b.state.states.pair_count());
      CHECK(a.state.states == b.state.states);  // every value and source of every pair
      CHECK(a.events == b.events);
      CHECK(a.goal_strings() == b.goal_strings());
      CHECK(a.usage_strings() == b.usage_strings());
      CHECK(a.knowledge.rounds == b.knowledge.rounds);
      CHECK(a.knowledge.filled == b.knowledge.filled);
      bool same_estimates = true;  // estimate and origin of every object at every frame (NaN = NaN)
      for (std::size_t k = 0; k < seq.object_count(); ++k) {
        for (std::size_t n = 0; n < seq.frame_count(); ++n) {
          same_estimates &= test::same_position(a.state.estimate(k, n), b.state.estimate(k, n)) &&
                            a.state.estimate_origin(k, n) == b.state.estimate_origin(k, n);
        }
      }
      CHECK(same_estimates);
      CHECK(a.state.occluder == b.state.occluder);
      CHECK(report_of(a) == report_of(b));
      stored += a.state.states.stored_pair_count(), all += a.state.states.pair_count();
    }
  }
  // The long session's objects mostly stay apart: far fewer pairs are stored than exist.
  CHECK(stored < all);
}
