// SPDX-License-Identifier: BSD-3-Clause
// For algorithm study (docs/study.md): the drop-out sweep, clean ablation of each rule,
// provenance that says Unknown, estimates consistent with the states, and the study API (raw
// states, per-pass records and hook, operator==, masking, chosen drop-outs in the generator).
#include "hand_tracks.hpp"
#include "helpers.hpp"
#include "scenarios.hpp"

#include <hifes/sim/paper_tasks.hpp>

#include <fstream>
#include <set>
#include <sstream>

using Facts = std::vector<std::string>;
using hifes::Source;

namespace {

const Facts stacked_goals{"(at dish-green shelf)", "(on dish-orange dish-green)"};

hifes::ObserveOptions rule_set(int off) {  // 0: all on; 1..5: that rule off
  hifes::ObserveOptions o;
  if (off == 1) o.rules.k1 = false;
  if (off == 2) o.rules.k2 = false;
  if (off == 3) o.rules.k3 = false;
  if (off == 4) o.rules.k4 = false;
  if (off == 5) o.rules.k5 = false;
  return o;
}

bool has_load(const hifes::ObserveResult& r) {
  for (const auto& e : r.events) {
    if (e.type == hifes::EventType::Load && e.object == 1 && e.other == std::optional<std::size_t>(0))
      return true;
  }
  return false;
}

/// The sweep's table, as docs/study.md shows it: per rate and rule set, the dropped-frame counts
/// (0..6) at which the LOAD is found.
std::string sweep_table() {
  std::ostringstream out;
  out << "| rule set | 15 Hz: LOAD found with frames dropped | 30 Hz: LOAD found with frames dropped "
         "|\n|---|---|---|\n";
  for (int off = 0; off <= 5; ++off) {
    out << "| " << (off == 0 ? std::string("K1..K5") : "without K" + std::to_string(off));
    for (double hz : {15.0, 30.0}) {
      std::string found;
      for (int drop = 0; drop <= 6; ++drop) {
        test::HandScene sc;
        sc.hz = hz, sc.dropped = drop;
        if (has_load(hifes::observe(test::hand_track(sc), rule_set(off))))
          found += (found.empty() ? "" : " ") + std::to_string(drop);
      }
      out << " | " << (found.empty() ? "none" : found);
    }
    out << " |\n";
  }
  return out.str();
}

std::string doc_block(const std::string& file, const std::string& name) {
  std::ifstream in(std::string(HIFES_SOURCE_DIR) + "/" + file);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string s = ss.str(), b = "<!-- " + name + ":begin -->\n", e = "<!-- " + name + ":end -->";
  const auto i = s.find(b), j = s.find(e);
  if (i == std::string::npos || j == std::string::npos) return "(no block " + name + " in " + file + ")";
  return s.substr(i + b.size(), j - i - b.size());
}

}  // namespace

TEST_CASE("drop-out sweep: two dishes, 0-6 frames dropped as the upper comes to rest, 15 and 30 Hz",
          "[study][sweep]") {
  for (double hz : {15.0, 30.0}) {
    for (int drop = 0; drop <= 6; ++drop) {
      for (int off = 0; off <= 5; ++off) {
        test::HandScene sc;
        sc.hz = hz, sc.dropped = drop;
        std::size_t rest = 0;
        const auto seq = test::hand_track(sc, &rest);
        const auto r = hifes::observe(seq, rule_set(off));
        INFO(hz << " Hz, " << drop << " dropped, without K" << off << ": " << test::join(r.goal_strings()));
        if (off == 0) CHECK(has_load(r));  // the full method finds it at every count
        // No goal lost where the LOAD is found (without K5 the hidden dish is never carried:
        // its place cannot be right, and it is not).
        if (has_load(r) && off != 5) CHECK(r.goal_strings() == stacked_goals);
        // The hidden dish's estimate does not sink while the upper one settles on it: until the
        // carry (5 s) it stays within 1 cm of where it rests, and moves only where it is carried.
        if (off == 0) {
          for (std::size_t n = 0; n < seq.frame_count() && seq.time(n) < 5.0; ++n) {
            CHECK((r.state.estimate(0, n) - Eigen::Vector3d(0.55, -0.15, 0.71)).norm() < 0.01);
            CHECK(r.state.estimate_origin(0, n).kind != hifes::EstimateKind::Carried);
          }
          bool carried = false;
          for (std::size_t n = 0; n < seq.frame_count(); ++n) {
            const auto& o = r.state.estimate_origin(0, n);
            if (o.kind == hifes::EstimateKind::Carried) {
              carried = true;
              CHECK(o.by == 1);
              CHECK(r.state.states.pair(0, 1).co_movement[n] == hifes::CoMovement::Yes);
            }
          }
          CHECK(carried);
        }
      }
    }
  }
  // The flip points are the ones docs/study.md documents.
  CHECK(sweep_table() == doc_block("docs/study.md", "sweep"));
}

namespace {

// The rules whose fills may change when rule x is off: x and the rules that read what x writes
// (K1, K2 write S_H, which K1's continuation, K3, K4, K5 and K6 read; K3 writes S_D, which no
// rule reads; K4 writes s_M of an unhidden object, which K5 reads of the occluder; K5 writes
// s_M of a hidden object and S_C, which only K5 reads, of a stack's middle object).
std::set<Source> closure(int x) {
  const std::set<Source> all{Source::K1, Source::K2, Source::K3,     Source::K4,
                             Source::K5, Source::K6, Source::Bridge, Source::Held};
  if (x == 1 || x == 2) return all;
  if (x == 3) return {Source::K3};
  if (x == 4) return {Source::K4, Source::K5};
  return {Source::K5};
}

template <typename T>
void check_changes(const T& full, const T& off, const std::set<Source>& c, Source x, const char* what) {
  for (std::size_t n = 0; n < full.size(); ++n) {
    CHECK(off.source(n) != x);
    if (full[n] == off[n] && full.source(n) == off.source(n)) continue;
    INFO(what << " at frame " << n << ": " << hifes::to_string(full.source(n)) << " -> "
              << hifes::to_string(off.source(n)));
    CHECK((full.source(n) == Source::Unknown || c.count(full.source(n)) == 1));
    CHECK((off.source(n) == Source::Unknown || (c.count(off.source(n)) == 1 && off.source(n) != x)));
  }
}

}  // namespace

namespace {
std::vector<test::Seq> ablation_tracks() {
  std::vector<test::Seq> tracks;
  hifes::sim::PaperTaskOptions po;
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    for (int t = 1; t <= 4; ++t)
      tracks.push_back(hifes::sim::generate(hifes::sim::paper_task(t, po), seed).track);
    for (auto make :
         {test::stack_of_three, test::two_carriers, test::into_and_out, test::t4_carried_unseen}) {
      tracks.push_back(hifes::sim::generate(make(po), seed).track);
    }
  }
  for (int drop : {0, 3, 6}) {
    test::HandScene sc;
    sc.dropped = drop;
    tracks.push_back(test::hand_track(sc));
  }
  return tracks;
}

/// Rule x off against all on, value by value, over the scenario set.
void check_ablation(int x) {
  static const std::vector<test::Seq> tracks = ablation_tracks();
  int changed = 0;
  for (const auto& seq : tracks) {
    hifes::ObserveOptions all;
    all.gate = false;
    const auto full = hifes::observe(seq, all);
    auto o = rule_set(x);
    o.gate = false;
    const auto off = hifes::observe(seq, o);
    const Source sx = static_cast<Source>(x);
    const auto c = closure(x);
    CHECK(off.knowledge.filled_by(sx) == 0);
    changed += full.state.states != off.state.states;
    for (std::size_t k = 0; k < seq.object_count(); ++k) {
      CHECK(full.state.states.object(k).recognizability == off.state.states.object(k).recognizability);
      check_changes(full.state.states.object(k).movement, off.state.states.object(k).movement, c, sx, "s_M");
    }
    for (std::size_t p = 0; p < full.state.states.pair_count(); ++p) {
      const auto a = full.state.states.pair_at(p);
      const auto b = off.state.states.pair_at(p);
      check_changes(a.distance, b.distance, c, sx, "S_D");
      check_changes(a.co_movement, b.co_movement, c, sx, "S_C");
      check_changes(a.hierarchy, b.hierarchy, c, sx, "S_H");
    }
  }
  CHECK(changed > 0);  // the rule fills something in this set
}
}  // namespace

TEST_CASE("ablation of K1: only K1 and the rules downstream of S_H change", "[study][ablation]") {
  check_ablation(1);
}
TEST_CASE("ablation of K2: only K2 and the rules downstream of S_H change", "[study][ablation]") {
  check_ablation(2);
}
TEST_CASE("ablation of K3: exactly the values K3 filled change, to Unknown", "[study][ablation]") {
  check_ablation(3);
}
TEST_CASE("ablation of K4: only K4 and K5 (which reads the occluder's movement) change",
          "[study][ablation]") {
  check_ablation(4);
}
TEST_CASE("ablation of K5: exactly the values K5 filled change", "[study][ablation]") { check_ablation(5); }

TEST_CASE("which rule each scenario needs: the table in docs/algorithm.md", "[study][ablation]") {
  struct Scenario {
    const char* name;
    hifes::sim::Script (*make)(const hifes::sim::PaperTaskOptions&);
    int task;
  };
  const Scenario scenarios[] = {{"T1", nullptr, 1},
                                {"T2", nullptr, 2},
                                {"T3", nullptr, 3},
                                {"T4", nullptr, 4},
                                {"stack of three", test::stack_of_three, 0},
                                {"two carriers", test::two_carriers, 0},
                                {"passing by", test::passing_by, 0},
                                {"into and out", test::into_and_out, 0},
                                {"T4 carried unseen", test::t4_carried_unseen, 0}};
  std::ostringstream out;
  out << "| demonstration (10 seeds, no drop-outs) | K1..K5 | without K1 | without K2 | without K3 | without "
         "K4 | without K5 |\n"
         "|---|---|---|---|---|---|---|\n";
  hifes::sim::PaperTaskOptions clean;
  clean.dropout = 0.0;
  for (const auto& sc : scenarios) {
    out << "| " << sc.name;
    for (int off = 0; off <= 5; ++off) {
      int ok = 0;
      for (std::uint64_t seed = 0; seed < 10; ++seed) {
        const auto script = sc.make != nullptr ? sc.make(clean) : hifes::sim::paper_task(sc.task, clean);
        const auto d = hifes::sim::generate(script, seed);
        const auto r = hifes::observe(d.track, rule_set(off));
        ok += r.goal_strings() == d.truth.goals && r.usage_strings() == d.truth.usages;
      }
      out << " | " << ok << "/10";
    }
    out << " |\n";
  }
  CHECK(out.str() == doc_block("docs/algorithm.md", "ablation"));
}

TEST_CASE("each rule writes only the variables the paper gives it", "[study][ablation]") {
  hifes::sim::PaperTaskOptions po;
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    for (auto make : {test::stack_of_three, test::two_carriers, test::t4_carried_unseen}) {
      const auto r = hifes::observe(hifes::sim::generate(make(po), seed).track);
      const auto& st = r.state.states;
      for (const auto& o : st.objects()) {
        for (Source s : o.movement.sources())
          CHECK((s == Source::Observed || s == Source::Unknown || s == Source::K4 || s == Source::K5));
      }
      for (std::size_t i = 0; i < st.pair_count(); ++i) {
        const auto p = st.pair_at(i);
        for (std::size_t n = 0; n < st.frame_count(); ++n) {
          const Source d = p.distance.source(n), c = p.co_movement.source(n), h = p.hierarchy.source(n);
          CHECK((d == Source::Observed || d == Source::Unknown || d == Source::K3 || d == Source::K6 ||
                 d == Source::Bridge || d == Source::Held));
          CHECK((c == Source::Observed || c == Source::Unknown || c == Source::K5));
          CHECK((h == Source::Observed || h == Source::Unknown || h == Source::K1 || h == Source::K2 ||
                 h == Source::K6 || h == Source::Bridge));
        }
      }
    }
  }
}

TEST_CASE("provenance says Unknown exactly where a value is Unknown", "[study][provenance]") {
  const auto d = hifes::sim::generate(hifes::sim::paper_task(4), 1);
  const auto r = hifes::observe(d.track);
  const std::size_t penguin = d.track.object_index("red-penguin"), box = d.track.object_index("orange-box");
  const auto& st = r.state.states;
  std::size_t unknown = 0;
  const auto check = [&](const auto& tl) {
    for (std::size_t n = 0; n < tl.size(); ++n) {
      CHECK(tl.is_unknown(n) == (tl.source(n) == Source::Unknown));
      CHECK(tl.is_filled(n) == (tl.source(n) != Source::Unknown && tl.source(n) != Source::Observed));
      unknown += tl.is_unknown(n);
    }
  };
  for (const auto& o : st.objects()) check(o.movement), check(o.recognizability);
  for (std::size_t i = 0; i < st.pair_count(); ++i) {
    const auto p = st.pair_at(i);
    check(p.distance), check(p.co_movement), check(p.hierarchy);
  }
  CHECK(unknown > 0);
  // Estimates say where they came from: the hidden penguin is carried by the box.
  bool carried_by_box = false;
  for (std::size_t n = 0; n < r.state.frame_count(); ++n) {
    const auto o = r.state.estimate_origin(penguin, n);
    carried_by_box |= o.kind == hifes::EstimateKind::Carried && o.by == box;
  }
  CHECK(carried_by_box);
}

TEST_CASE("study API: raw states, per-pass records and hook, operator==, masking, chosen drop-outs",
          "[study][api]") {
  const auto seq = test::hand_track({});
  hifes::ObserveOptions o;
  o.keep_raw = true;
  std::size_t hooked = 0, calls = 0;
  o.hook = [&](const hifes::PassRecord& p, const hifes::InferenceState& s) {
    ++calls;
    hooked += p.filled;
    CHECK(s.frame_count() == seq.frame_count());
  };
  const auto r = hifes::observe(seq, o);
  REQUIRE(r.raw.has_value());
  CHECK(r.raw->states == hifes::compute_raw_states(seq, {}));
  CHECK(r.raw->states != r.state.states);
  std::size_t filled = 0;
  for (auto f : r.knowledge.filled) filled += f;
  CHECK(hooked == filled);  // each value is filled once, by one pass
  CHECK(calls == r.knowledge.passes.size());
  CHECK(r.knowledge.passes.back().round == r.knowledge.rounds);
  for (const auto& p : r.knowledge.passes) {
    if (p.round == r.knowledge.rounds) CHECK(p.filled == 0);  // the last round changes nothing
  }
  // Without the hook and raw, the same result.
  const auto plain = hifes::observe(seq);
  CHECK(plain.state.states == r.state.states);
  CHECK(plain.goal_strings() == r.goal_strings());

  // Masking edits a sequence in place.
  auto m = seq;
  m.mask(40, 1);
  CHECK_FALSE(m.at(40, 1).recognized);
  CHECK(m.at(40, 0) == seq.at(40, 0));
  m.mask_frame(41);
  CHECK_FALSE(m.at(41, 0).recognized);
  CHECK_FALSE(m.at(41, 1).recognized);
  CHECK(m.places() == seq.places());
  CHECK_THROWS_AS(m.mask(m.frame_count(), 0), hifes::InvalidArgument);
  CHECK_THROWS_AS(m.mask(0, 2), hifes::InvalidArgument);
  CHECK_THROWS_AS(m.mask_frame(m.frame_count()), hifes::InvalidArgument);

  // The generator drops chosen frames by index.
  auto s = hifes::sim::paper_task(2);
  s.tracker.dropout = 0.0;
  s.tracker.drops = {{30, 34, "dish-orange"}, {50, 51, ""}};
  const auto d = hifes::sim::generate(s, 4);
  for (std::size_t n = 28; n < 36; ++n) {
    CHECK((d.truth.visibility[1][n] == hifes::sim::Visibility::Dropout) == (n >= 30 && n < 34));
    if (n >= 30 && n < 34) CHECK_FALSE(d.track.at(n, 1).recognized);
  }
  CHECK_FALSE(d.track.at(50, 0).recognized);
  CHECK_FALSE(d.track.at(50, 1).recognized);
  s.tracker.drops = {{3, 2, ""}};
  CHECK_THROWS_AS(hifes::sim::generate(s, 4), hifes::InvalidArgument);
  s.tracker.drops = {{2, 3, "nobody"}};
  CHECK_THROWS_AS(hifes::sim::generate(s, 4), hifes::InvalidArgument);
}
