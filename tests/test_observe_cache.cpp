// SPDX-License-Identifier: BSD-3-Clause
// What the Observer keeps between evaluations of a growing track: the raw state
// (infer/raw_cache.hpp) and the gate's coincide and speed decisions (GateCache). After every
// frame, and with the accepted detections changing anywhere, they are what the whole track
// gives computed anew, value for value, the stored pairs included.
#include "hand_tracks.hpp"
#include "helpers.hpp"
#include "scenarios.hpp"

#include <hifes/detail/random.hpp>
#include <hifes/infer/gate.hpp>
#include <hifes/infer/observer.hpp>
#include <hifes/infer/raw_cache.hpp>
#include <hifes/sim/paper_tasks.hpp>
#include <hifes/track/io.hpp>

#include <algorithm>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace {

using Accepted = hifes::detail::Accepted;

// The first difference in positions or moving velocities of two states, or empty.
std::string kinematic_differences(const hifes::InferenceState& a, const hifes::InferenceState& b) {
  std::ostringstream out;
  for (std::size_t k = 0; k < a.object_count(); ++k) {
    for (std::size_t n = 0; n < a.frame_count(); ++n) {
      if (!test::same_position(a.position[k][n], b.position[k][n]))
        out << "position " << k << "@" << n << "; ";
      if (!test::same_position(a.states.moving_velocity(k, n), b.states.moving_velocity(k, n)))
        out << "velocity " << k << "@" << n << "; ";
    }
  }
  return out.str();
}

// The first difference of two raw states, or empty: every value and source, which pairs are
// stored, positions, occluders and the moving velocities.
std::string differences(const hifes::InferenceState& a, const hifes::InferenceState& b) {
  std::ostringstream out;
  if (a.frame_count() != b.frame_count() || a.object_count() != b.object_count()) return "sizes differ";
  if (!(a.states == b.states)) out << "state variables; ";
  if (a.states.stored_pair_count() != b.states.stored_pair_count()) out << "stored pair count; ";
  for (std::size_t i = 0; i < a.states.pair_count(); ++i) {
    const auto p = a.states.pair_at(i).pair;
    if (a.states.is_stored(p.first, p.second) != b.states.is_stored(p.first, p.second))
      out << "pair " << p.first << "-" << p.second << " stored; ";
  }
  out << kinematic_differences(a, b);
  for (std::size_t k = 0; k < a.object_count(); ++k) {
    if (a.occluder[k] != b.occluder[k]) out << "occluder " << k << "; ";
  }
  if (a.has_estimates() || b.has_estimates()) out << "estimates; ";
  return out.str();
}

// Streams @p seq frame by frame into a cache, each update compared with the state computed
// anew. With @p churn, each update drops a few detections anywhere (and restores earlier
// drops), as a gate whose decisions change. @return the updates that built the state anew.
std::size_t check_stream(const std::string& name, const test::Seq& seq, bool churn,
                         hifes::PairStorage storage = hifes::PairStorage::Interacting,
                         std::size_t every = 1) {
  INFO(name << (churn ? ", detections dropped and restored" : ""));
  const std::size_t no = seq.object_count();
  hifes::Parameters params;
  hifes::Extensions ext;
  test::Seq grown = seq.header();
  hifes::detail::RawStateCache<double> cache;
  std::optional<hifes::InferenceState> before;  // the state when dirty() was last cleared
  hifes::detail::Rng rng(7);
  for (std::size_t n = 0; n < seq.frame_count(); ++n) {
    const auto f = seq.frame(n);
    grown.append_frame(f.time(), std::vector<hifes::Observation<double>>(f.begin(), f.end()));
    if (n % every != 0 && n + 1 != seq.frame_count()) continue;
    std::optional<Accepted> mask;
    if (churn && rng.uniform() < 0.7) {
      mask = Accepted(no, hifes::detail::FrameVector<std::uint8_t>(n + 1, 1));
      // Mostly near the end, as the gate's decisions change, sometimes anywhere.
      for (int d = 0; d < 3; ++d) {
        const std::size_t back = rng.uniform() < 0.8 ? rng.next() % 20 : rng.next() % (n + 1);
        const std::size_t k = rng.next() % no;
        if (back > n) continue;
        (*mask)[k][n - back] = 0;
        if (d == 0) (*mask)[(k + 1) % no][n - back] = 0;  // two objects at one frame (often a pair)
      }
    }
    const Accepted* m = mask ? &*mask : nullptr;
    const std::size_t rebuilds = cache.rebuilds();
    const auto& raw = cache.update(grown, params, ext, storage, m);
    // No positions kept there (the track has them), no occluders (none): completed, the state is
    // inference_state()'s.
    for (const auto& p : raw.position) REQUIRE(p.empty());
    for (const auto& o : raw.occluder) REQUIRE(o.empty());
    auto kept = raw;
    cache.complete(kept);
    const auto anew = hifes::detail::inference_state(grown, params, ext, storage, m);
    const std::string diff = differences(kept, anew);
    INFO("after frame " << n);
    REQUIRE(diff.empty());
    // Each stored pair's Near frames, as counted: those of the state computed anew.
    for (std::size_t i = 0; i < anew.states.stored_pair_count() && storage == hifes::PairStorage::Interacting;
         ++i) {
      const auto& ps = anew.states.stored_at(i);
      const auto near = static_cast<std::uint32_t>(
          std::count(ps.distance.values().begin(), ps.distance.values().end(), hifes::Distance::Near));
      REQUIRE(cache.near_frames(ps.pair.first, ps.pair.second) == near);
    }
    // dirty(): nothing of an object changed before its dirty frame since the last update.
    const auto& dirty = cache.dirty();
    REQUIRE(dirty.size() == no);
    for (std::size_t k = 0; k < no && before && cache.rebuilds() == rebuilds; ++k) {
      INFO("object " << k << ", dirty from " << dirty[k]);
      for (std::size_t t = 0; t < std::min(dirty[k], before->frame_count()); ++t) {
        REQUIRE(kept.rec(k, t) == before->rec(k, t));
        REQUIRE(test::same_position(kept.position[k][t], before->position[k][t]));
        REQUIRE(test::same_position(kept.states.moving_velocity(k, t), before->states.moving_velocity(k, t)));
      }
    }
    if (cache.rebuilds() != rebuilds)
      CHECK(std::all_of(dirty.begin(), dirty.end(), [](std::size_t d) { return d == 0; }));
    if (n % 2 == 0) {  // dirty() accumulates over updates until cleared
      cache.clear_dirty();
      before = kept;
    }
  }
  return cache.rebuilds();
}

std::string warning_text(const std::vector<hifes::Warning>& ws);

// The hand-written scenes at 2, 7 and 30 Hz, with drop-outs and a miss as it comes to rest,
// visible fractions reported: as written, with the names swapped (the other object order), and
// (on or over) lifted off again.
std::vector<std::pair<std::string, test::Seq>> hand_scenes() {
  std::vector<std::pair<std::string, test::Seq>> out;
  for (auto bring : {test::Bring::On, test::Bring::Over, test::Bring::Into}) {
    for (double hz : {2.0, 7.0, 30.0}) {
      test::HandScene sc;
      sc.hz = hz;
      sc.bring = bring;
      sc.dropped = 4;
      sc.visible_fraction = true;  // raw S_H from the visible fractions (partial occlusion)
      sc.miss_at_stop = true;
      const std::string name = "hand scene at " + std::to_string(hz) + " Hz";
      out.emplace_back(name, test::hand_track(sc));
      test::HandScene swapped = sc;
      swapped.lower = "zz-lower";
      swapped.upper = "aa-upper";
      out.emplace_back(name + ", names swapped", test::hand_track(swapped));
      if (bring == test::Bring::Into) continue;
      sc.lift_off = true;
      out.emplace_back(name + ", lifted off", test::hand_track(sc));
    }
  }
  return out;
}

// Five objects sliding about at @p hz, with false detections a tracker makes: spikes far away
// (speed), another object's blob (coincide), and short glimpses after long gaps (blip).
test::Seq hostile_stream(double hz, std::uint64_t seed) {
  hifes::detail::Rng rng(seed);
  const int frames = static_cast<int>(12.0 * hz);
  return test::frames({"a", "b", "c", "d", "e"}, frames, hz, [&](int i, double t) {
    std::vector<test::Obs> row;
    for (int k = 0; k < 5; ++k) {
      const double x = 0.3 + 0.1 * k + 0.05 * std::sin(0.7 * t + k), y = 0.02 * k * std::cos(t);
      if (k == 4 && (t < 3.0 || (t > 3.1 && t < 6.0) || t > 6.1)) {  // e: seen in two glimpses only
        row.push_back(test::gone());
        continue;
      }
      row.push_back(test::at(x, y, 0.75));
    }
    const double u = rng.uniform();
    const std::size_t k = rng.next() % 4;
    if (u < 0.08) row[k] = test::at(2.0 * rng.uniform(), 1.0, 0.75);  // a spike
    if (u > 0.92 && i > 0) row[k] = row[(k + 1) % 4];                 // the neighbour's blob
    if (u > 0.5 && u < 0.55) row[k] = test::gone();                   // a miss
    return row;
  });
}

// Three objects in view at @p hz, one of them (b) out of view for 3 s with a glimpse of it far
// away midway (a blip, dropped), then seen again: after the blip is settled, each gate's first
// round (which decides it anew) reads a mask that the final state does not have.
test::Seq glimpse_stream(double hz) {
  const int frames = static_cast<int>(10.0 * hz);
  return test::frames({"a", "b", "c"}, frames, hz, [&](int, double t) {
    std::vector<test::Obs> row;
    for (int k = 0; k < 3; ++k) row.push_back(test::at(0.3 + 0.2 * k + 0.03 * std::sin(t + k), 0.1, 0.75));
    if (t > 2.0 && t < 5.0) row[1] = std::abs(t - 3.5) * hz < 0.51 ? test::at(1.5, 1.0, 0.75) : test::gone();
    return row;
  });
}

// The hostile streams at 2-30 Hz, three seeds each (one under the sanitizers, test::sweep_share):
// @p fn(name, seed, stream).
template <typename F>
void for_each_hostile_stream(F fn) {
  const auto seeds = static_cast<std::uint64_t>(test::sweep_share(3));
  for (double hz : {2.0, 7.0, 15.0, 30.0}) {
    for (std::uint64_t seed = 1; seed <= seeds; ++seed) fn(hz, seed, hostile_stream(hz, seed));
  }
}

}  // namespace

TEST_CASE("gate cache: coincide and speed decided frame by frame are the whole track's",
          "[raw_cache][gate]") {
  std::size_t dropped = 0;
  for_each_hostile_stream([&](double hz, std::uint64_t seed, const test::Seq& seq) {
    {
      hifes::Parameters params;
      for (const double coincide : {params.gate_coincide, 0.0}) {
        params.gate_coincide = coincide;
        hifes::detail::GateCache<double> cache;
        hifes::detail::RawStateCache<double> raw;
        const hifes::PairStorage storage = hifes::PairStorage::Interacting;
        hifes::detail::Rng rng(seed);
        test::Seq grown = seq.header();
        for (std::size_t n = 0; n < seq.frame_count(); ++n) {
          const auto f = seq.frame(n);
          grown.append_frame(f.time(), std::vector<hifes::Observation<double>>(f.begin(), f.end()));
          hifes::detail::Gate<double> kept(grown, params, true), anew(grown, params);
          cache.coincide_and_speed(kept);
          if (params.gate_coincide > 0.0) anew.coincide();
          anew.speed();
          INFO(hz << " Hz, seed " << seed << ", coincide " << coincide << ", after frame " << n);
          REQUIRE(kept.keep == anew.keep);
          REQUIRE(kept.why == anew.why);
          REQUIRE(kept.dropped_any == anew.dropped_any);
          CHECK(cache.early() == anew.coincide_and_speed_drops());
          // The raw state read with the gate's hint (touched): the mask's, blips undone included.
          const auto raw_is = [&](const hifes::detail::Accepted& mask) {
            auto r = raw.update(grown, params, {}, storage, &mask, &kept.touched);
            raw.complete(r);
            kept.untouch();
            return differences(r, hifes::detail::inference_state(grown, params, {}, storage, &mask));
          };
          REQUIRE(raw_is(kept.keep).empty());
          // The runs the blip rule reads, brought up to date from where keep changed: those
          // listed anew from the whole mask.
          const auto runs_are_listed = [&]() {
            kept.list_runs();
            hifes::detail::Gate<double> all(grown, params, true);
            all.keep = kept.keep;
            std::fill(all.stale.begin(), all.stale.end(), 0);
            all.list_runs();
            for (std::size_t k = 0; k < grown.object_count(); ++k) {
              INFO("object " << k);
              REQUIRE(kept.runs[k].size() == all.runs[k].size());
              for (std::size_t i = 0; i < all.runs[k].size(); ++i)
                REQUIRE(std::tie(kept.runs[k][i].a, kept.runs[k][i].b) ==
                        std::tie(all.runs[k][i].a, all.runs[k][i].b));
              REQUIRE(kept.candidate[k] == all.candidate[k]);
            }
          };
          runs_are_listed();
          // Blips, as rounds would drop them (undone at the next frame's start): a whole run, or
          // a detection.
          for (int d = 0; d < 2; ++d) {
            const std::size_t k = rng.next() % grown.object_count();
            std::size_t m = rng.next() % (n + 1);
            const bool whole = rng.uniform() < 0.5;
            while (whole && m > 0 && kept.keep[k][m - 1]) --m;
            for (; m <= n && kept.keep[k][m]; ++m) {
              kept.drop(k, m, hifes::GateRule::Blip);
              if (!whole) break;
            }
          }
          REQUIRE(raw_is(kept.keep).empty());
          runs_are_listed();
          cache.keep(kept);  // the masks back, for the next frame
          if (n + 1 == seq.frame_count()) {
            for (const auto& w : anew.why)
              dropped += static_cast<std::size_t>(
                  std::count_if(w.begin(), w.end(), [](std::uint8_t x) { return x != 0; }));
          }
        }
      }
    }
  });
  CHECK(dropped > 50);  // the rules had something to decide
}

// The whole gate (coincide, speed and the blip rounds with their knowledge) with its decisions
// and the raw state kept frame by frame: what it gives on the whole track, every frame.
TEST_CASE("gate cache: the whole gate, blip rounds included, frame by frame is the whole track's",
          "[raw_cache][gate]") {
  std::size_t blips = 0;
  for_each_hostile_stream([&](double hz, std::uint64_t seed, const test::Seq& seq) {
    {
      const hifes::Parameters params;
      hifes::detail::GateCache<double> decided;
      hifes::detail::RawStateCache<double> raw;
      test::Seq grown = seq.header();
      for (std::size_t n = 0; n < seq.frame_count(); ++n) {
        const auto f = seq.frame(n);
        grown.append_frame(f.time(), std::vector<hifes::Observation<double>>(f.begin(), f.end()));
        hifes::GateReport kept, anew;
        const auto none =
            hifes::detail::gate_accepted(grown, params, &kept, {}, nullptr, nullptr, {},
                                         hifes::PairStorage::Interacting, &raw, &decided, nullptr);
        const auto whole = hifes::detail::gate_accepted(grown, params, &anew, {}, nullptr, nullptr);
        INFO(hz << " Hz, seed " << seed << ", after frame " << n);
        CHECK_FALSE(none.has_value());                              // the masks stay in the cache
        REQUIRE((decided.mask() != nullptr) == whole.has_value());  // null: nothing dropped
        if (whole) REQUIRE(*decided.mask() == *whole);
        REQUIRE(kept.dropped.size() == anew.dropped.size());
        for (std::size_t i = 0; i < kept.dropped.size(); ++i) {
          const auto &a = kept.dropped[i], &b = anew.dropped[i];
          REQUIRE(std::tie(a.object, a.frame, a.rule) == std::tie(b.object, b.frame, b.rule));
        }
        // The raw state the rounds read is the last one's mask.
        auto read = raw.update(grown, params, {}, hifes::PairStorage::Interacting, decided.mask(),
                               &decided.touched());
        raw.complete(read);
        CHECK(differences(read, hifes::detail::inference_state(
                                    grown, params, {}, hifes::PairStorage::Interacting, decided.mask()))
                  .empty());
        decided.untouch();
        if (n + 1 == seq.frame_count()) {
          for (const auto& d : anew.dropped) blips += d.rule == hifes::GateRule::Blip ? 1 : 0;
        }
      }
    }
  });
  CHECK(blips > 5);  // the blip rule had something to decide
}

TEST_CASE("raw cache: every frame of the shipped tracks gives the state computed anew", "[raw_cache]") {
  for (const char* f : {"t1.csv", "t2.csv", "t3.csv", "t4.csv"}) {
    const auto seq = hifes::read_track_file(std::string(HIFES_SOURCE_DIR) + "/examples/data/" + f);
    // Only the first update builds it: every later one extends it.
    CHECK(check_stream(f, seq, false) == 1);
    (void)check_stream(f, seq, true);
    (void)check_stream(f, seq, true, hifes::PairStorage::All, 3);
  }
}

TEST_CASE("raw cache: hand-written scenes at other rates, orders and visible fractions", "[raw_cache]") {
  for (const auto& [name, seq] : hand_scenes()) (void)check_stream(name, seq, true);
}

TEST_CASE("raw cache: generated demonstrations and a crowd, pairs stored as they first come near",
          "[raw_cache][n-objects]") {
  hifes::sim::PaperTaskOptions po;  // frame-outs and drop-outs
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    (void)check_stream("stack of three", hifes::sim::generate(test::stack_of_three(po), seed).track, true, {},
                       2);
    (void)check_stream("two carriers", hifes::sim::generate(test::two_carriers(po), seed).track, true, {}, 2);
    (void)check_stream("into and out", hifes::sim::generate(test::into_and_out(po), seed).track, false, {},
                       2);
  }
  // A crowd: pairs come within d_near one after another, long after the start.
  const auto crowd = test::crowd_session(6, 10, 20.0);
  CHECK(check_stream("crowd", crowd, false, {}, 5) == 1);
  (void)check_stream("crowd", crowd, true, {}, 5);
}

TEST_CASE("raw cache: a gate dropping a pair's only Near frame unstores it, by building anew",
          "[raw_cache]") {
  // a and b are near in frame 3 only; dropping b's detection there leaves them never near.
  const auto seq = test::frames({"a", "b"}, 8, 10.0, [](int i, double) {
    return std::vector<test::Obs>{test::at(0.0, 0, 0), test::at(i == 3 ? 0.05 : 0.5, 0, 0)};
  });
  const std::size_t no = 2, nf = seq.frame_count();
  hifes::detail::RawStateCache<double> cache;
  const auto& first = cache.update(seq, {}, {}, hifes::PairStorage::Interacting, nullptr);
  CHECK(first.states.is_stored(0, 1));
  Accepted mask(no, hifes::detail::FrameVector<std::uint8_t>(nf, 1));
  mask[1][3] = 0;
  auto second = cache.update(seq, {}, {}, hifes::PairStorage::Interacting, &mask);
  cache.complete(second);
  CHECK_FALSE(second.states.is_stored(0, 1));
  CHECK(cache.rebuilds() == 2);
  CHECK(
      differences(second, hifes::detail::inference_state(seq, {}, {}, hifes::PairStorage::Interacting, &mask))
          .empty());
  // Other parameters: built anew, with them.
  hifes::Parameters wide;
  wide.d_near = 1.0;
  const auto& third = cache.update(seq, wide, {}, hifes::PairStorage::Interacting, &mask);
  CHECK(third.states.is_stored(0, 1));
  CHECK(cache.rebuilds() == 3);
}

TEST_CASE("raw cache: a pair's Near frames are counted once, whatever else changes", "[raw_cache]") {
  // a and b near at frame 5 only; c changes earlier (its detection at frame 1 dropped, then
  // restored), which must not count frame 5 again: dropping b there then unstores the pair.
  const auto seq = test::frames({"a", "b", "c"}, 8, 10.0, [](int i, double) {
    return std::vector<test::Obs>{test::at(0.0, 0, 0), test::at(i == 5 ? 0.05 : 0.5, 0, 0),
                                  test::at(2.0, 0, 0)};
  });
  const std::size_t nf = seq.frame_count();
  const auto storage = hifes::PairStorage::Interacting;
  hifes::detail::RawStateCache<double> cache;
  (void)cache.update(seq, {}, {}, storage, nullptr);
  Accepted mask(3, hifes::detail::FrameVector<std::uint8_t>(nf, 1));
  mask[2][1] = 0;
  (void)cache.update(seq, {}, {}, storage, &mask);
  mask[2][1] = 1;
  (void)cache.update(seq, {}, {}, storage, &mask);
  CHECK(cache.rebuilds() == 1);
  mask[1][5] = 0;
  auto kept = cache.update(seq, {}, {}, storage, &mask);
  cache.complete(kept);
  CHECK_FALSE(kept.states.is_stored(0, 1));
  CHECK(differences(kept, hifes::detail::inference_state(seq, {}, {}, storage, &mask)).empty());
}

TEST_CASE("raw cache: the observer's result at every evaluation is observe() of the frames so far",
          "[raw_cache][observer]") {
  std::vector<std::pair<std::string, test::Seq>> streams;
  for (const char* f : {"t2.csv", "t4.csv"})
    streams.emplace_back(f, hifes::read_track_file(std::string(HIFES_SOURCE_DIR) + "/examples/data/" + f));
  for (double hz : {7.0, 30.0}) {
    streams.emplace_back("hostile at " + std::to_string(hz) + " Hz", hostile_stream(hz, 5));
    streams.emplace_back("a glimpse at " + std::to_string(hz) + " Hz", glimpse_stream(hz));
  }
  hifes::sim::PaperTaskOptions po;  // frame-outs and drop-outs
  streams.emplace_back("T3", hifes::sim::generate(hifes::sim::paper_task(3, po), 1).track);
  streams.emplace_back("stack of three", hifes::sim::generate(test::stack_of_three(po), 2).track);
  streams.emplace_back("T4 carried unseen", hifes::sim::generate(test::t4_carried_unseen(po), 3).track);
  test::HandScene careful;  // a careful hand: the hiding a moment after the stop (late_hiding)
  careful.come = 7.0, careful.carry = false, careful.duration = 11.0;
  streams.emplace_back("a careful hand", test::hand_track(careful));
  test::HandScene slow;  // a hand too slow to be seen moving: a slow-motion warning
  slow.come = 12.0, slow.carry = false, slow.duration = 16.0;
  streams.emplace_back("a slow hand", test::hand_track(slow));
  test::StackScene st;  // a stack on a carried tray (k1_above, hidden_load)
  st.hz = 15.0, st.bottom_seen = true, st.carry = true;
  streams.emplace_back("a stack on a carried tray", test::stack_track({"tray", "plate", "bowl"}, st));
  for (const auto& [f, seq] : streams) {
    hifes::ObserverOptions every_frame;
    every_frame.period = 0.0;
    hifes::Observer<double> obs(seq.header(), every_frame);
    std::size_t evaluations = 0;
    for (std::size_t n = 0; n < seq.frame_count(); ++n) {
      const auto fr = seq.frame(n);
      (void)obs.push(fr.time(), std::vector<hifes::Observation<double>>(fr.begin(), fr.end()));
      if (obs.evaluations() == evaluations) continue;
      evaluations = obs.evaluations();
      const auto now = hifes::observe(obs.track());
      INFO(f << " after frame " << n);
      REQUIRE(obs.result().state.states == now.state.states);
      REQUIRE(obs.result().events == now.events);
      REQUIRE(obs.result().gate.dropped.size() == now.gate.dropped.size());
      REQUIRE(obs.result().task.relations.size() == now.task.relations.size());
      REQUIRE(obs.result().knowledge.filled == now.knowledge.filled);
      REQUIRE(warning_text(obs.result().warnings) == warning_text(now.warnings));
      for (std::size_t k = 0; k < now.state.object_count(); ++k) {
        for (std::size_t t = 0; t < now.state.frame_count(); ++t) {
          REQUIRE(test::same_position(obs.result().state.estimate(k, t), now.state.estimate(k, t)));
          REQUIRE(obs.result().state.estimate_origin(k, t) == now.state.estimate_origin(k, t));
        }
        REQUIRE(obs.result().state.occluder[k] == now.state.occluder[k]);
      }
    }
    CHECK(evaluations == seq.frame_count());
    // The knowledge ran in place, not on a copy of the whole, at all but a few evaluations:
    // blips included (the gate's first round starts from the last one's first round).
    INFO(f << ": " << obs.whole_knowledge_runs() << " whole knowledge runs");
    CHECK(obs.whole_knowledge_runs() <= 3);
    if (f.rfind("a glimpse", 0) == 0) {  // the blip was dropped, and the stream had to be gated
      std::size_t blips = 0;
      for (const auto& d : obs.result().gate.dropped) blips += d.rule == hifes::GateRule::Blip ? 1 : 0;
      CHECK(blips >= 1);
    }
  }
}

namespace {
std::string warning_text(const std::vector<hifes::Warning>& ws) {
  std::ostringstream o;
  for (const auto& w : ws) {
    o << hifes::to_string(w.code) << " | " << w.message << " | "
      << (w.object ? std::to_string(*w.object) : "-") << " | " << (w.frame ? std::to_string(*w.frame) : "-")
      << " | " << (w.time ? std::to_string(*w.time) : "-") << "\n";
  }
  return o.str();
}
}  // namespace

TEST_CASE("sanity cache: a growing track's warnings are the whole track's, after every frame",
          "[raw_cache][warnings]") {
  test::HandScene sc;
  const auto good = test::hand_track(sc);
  const auto rebuilt = [&](auto&& edit) { return test::edited(good, edit); };
  const std::vector<std::pair<std::string, test::Seq>> tracks = {
      {"good", good},
      {"milliseconds", rebuilt([](std::size_t, double& t, auto&) { t *= 1000.0; })},
      {"microseconds", rebuilt([](std::size_t, double& t, auto&) { t *= 1e-4; })},
      {"millimetres", rebuilt([](std::size_t, double&, auto& f) {
         for (auto& o : f) o.position *= 1000.0;
       })},
      {"fast from frame 30", rebuilt([](std::size_t n, double&, auto& f) {
         if (n >= 30) f[1].position.x() += 3.0 * static_cast<double>(n - 30);
       })},
      {"swapped at 20", rebuilt([](std::size_t n, double&, auto& f) {
         if (n == 20) std::swap(f[0], f[1]);
       })},
      {"never seen", rebuilt([](std::size_t, double&, auto& f) { f[0] = test::Obs::unseen(); })},
      {"hostile", hostile_stream(15.0, 3)}};
  std::size_t warned = 0;
  for (const auto& [name, seq] : tracks) {
    hifes::detail::SanityCache<double> cache;
    test::Seq grown = seq.header();
    for (std::size_t n = 0; n < seq.frame_count(); ++n) {
      const auto f = seq.frame(n);
      grown.append_frame(f.time(), std::vector<hifes::Observation<double>>(f.begin(), f.end()));
      hifes::GateReport gate;
      (void)hifes::gate_detections(grown, {}, &gate);
      INFO(name << " after frame " << n);
      REQUIRE(warning_text(cache.warnings(grown, gate)) == warning_text(hifes::sanity_warnings(grown, gate)));
    }
    warned += hifes::sanity_warnings(seq).empty() ? 0U : 1U;
  }
  // All but the good one and the hostile one warn (its false detections are single frames: the
  // gate's business, not a units mistake): the scan had something to find.
  CHECK(warned == tracks.size() - 2);
}

TEST_CASE("sanity cache: the running median frame period is the median of all, whatever the order",
          "[raw_cache][warnings]") {
  hifes::detail::Rng rng(11);
  for (int trial = 0; trial < 40; ++trial) {
    test::Seq s({"a"});
    hifes::detail::RunningMedian median;
    double t = 0.0;
    for (int n = 0; n < 60; ++n) {
      // Periods from a few values (ties) or spread, rising and falling.
      const double dt =
          trial % 2 == 0 ? 0.01 * static_cast<double>(1 + rng.next() % 4) : rng.uniform(0.001, 2.0);
      t += dt;
      s.append_frame(t, {test::at(0, 0, 0)});
      if (n > 0) median.add(s.time(static_cast<std::size_t>(n)) - s.time(static_cast<std::size_t>(n - 1)));
      REQUIRE(median.median() == hifes::detail::median_period(s));
    }
  }
}

namespace {
// The first differences of two states after the knowledge: state variables with sources,
// occluders, estimates and their origins.
std::string knowledge_differences(const hifes::InferenceState& a, const hifes::InferenceState& b) {
  std::ostringstream out;
  if (a.frame_count() != b.frame_count()) return "frame counts";
  if (!(a.states == b.states)) {
    for (std::size_t k = 0; k < a.object_count(); ++k) {
      const auto &x = a.states.object(k).movement, &y = b.states.object(k).movement;
      for (std::size_t n = 0; n < a.frame_count(); ++n) {
        if (x[n] != y[n] || x.source(n) != y.source(n)) {
          out << "s_M " << k << "@" << n << "; ";
          break;
        }
      }
    }
    out << "state variables; ";
  }
  for (std::size_t k = 0; k < a.object_count(); ++k) {
    if (a.occluder[k] != b.occluder[k]) out << "occluder " << k << "; ";
    for (std::size_t n = 0; n < a.frame_count(); ++n) {
      if (!test::same_position(a.estimate(k, n), b.estimate(k, n)) ||
          !(a.estimate_origin(k, n) == b.estimate_origin(k, n))) {
        out << "estimate " << k << "@" << n << "; ";
        break;
      }
    }
  }
  return out.str();
}

// Every field of a learned task, as text (for comparing two).
std::string task_text(const hifes::LearnedTask& t) {
  std::ostringstream out;
  const auto opt = [&](const auto& o) -> std::ostringstream& {
    if (o)
      out << *o;
    else
      out << "-";
    return out;
  };
  for (const auto& r : t.relations) {
    out << "R " << static_cast<int>(r.kind) << " " << r.object << " " << r.carrier << " " << r.start_frame
        << " ";
    opt(r.end_frame) << " ";
    opt(r.carried_frame) << " " << r.transient << r.initial << r.covered << " " << r.rise << "\n";
  }
  for (const auto& u : t.usages)
    out << "U " << static_cast<int>(u.kind) << " " << u.object << " " << u.relation << " " << u.frame << "\n";
  for (const auto& g : t.goals) {
    out << "G " << static_cast<int>(g.kind) << " " << g.object << " ";
    opt(g.other) << " " << g.place << " ";
    opt(g.relation) << "\n";
  }
  for (const auto k : t.unplaced) out << "P " << k << "\n";
  return out.str();
}

// The knowledge of each stage of @p seq (every @p step frames) computed in place in the last
// stage's state, only from the frames that stage settled (run_knowledge_in_place(), as the
// Observer's evaluations run it, with the raw state and its dirty frames from a RawStateCache;
// and again with every frame marked dirty): the knowledge of the whole stage, sources and
// values filled included. With @p churn, detections of the new frames are dropped, by a mask
// for an update that is not brought in and by another for the one that is (as the gate's
// rounds do).
// @return how many stages ran from a frame after the start.
std::size_t check_knowledge_from(const std::string& name, const test::Seq& seq, std::size_t step,
                                 const hifes::KnowledgeSwitches& rules = {}, bool churn = false) {
  INFO(name << (churn ? ", new detections dropped" : ""));
  const std::size_t no = seq.object_count();
  std::optional<hifes::InferenceState> done;
  hifes::KnowledgeReport done_report;
  hifes::detail::RawStateCache<double> cache;
  hifes::detail::EventCache events;  // the last stage's events
  hifes::detail::TaskCache task;     // and its task
  hifes::detail::Rng rng(11);
  std::optional<Accepted> last;  // the last stage's mask
  const hifes::PairStorage storage = hifes::PairStorage::Interacting;
  std::size_t restricted = 0;
  for (std::size_t nf = step; nf < seq.frame_count() + step; nf += step) {
    const std::size_t n2 = std::min(nf, seq.frame_count()), n1 = done ? done->frame_count() : 0;
    test::Seq stage = seq.header();
    for (std::size_t n = 0; n < n2; ++n) {
      const auto f = seq.frame(n);
      stage.append_frame(f.time(), std::vector<hifes::Observation<double>>(f.begin(), f.end()));
    }
    // A mask that keeps the last stage's and drops a few new detections.
    const auto mask = [&]() {
      Accepted m(no, hifes::detail::FrameVector<std::uint8_t>(n2, 1));
      for (std::size_t k = 0; k < no && last; ++k)
        std::copy((*last)[k].begin(), (*last)[k].end(), m[k].begin());
      for (int d = 0; d < 2 && n2 > n1; ++d) m[rng.next() % no][n1 + rng.next() % (n2 - n1)] = 0;
      return m;
    };
    std::optional<Accepted> m;
    if (churn) {
      const Accepted between = mask();  // an update not brought in
      (void)cache.update(stage, {}, {}, storage, &between);
      m = mask();
    }
    const Accepted* mp = m ? &*m : nullptr;
    auto full = hifes::detail::inference_state(stage, {}, {}, storage, mp);
    const hifes::KnowledgeReport report = hifes::run_knowledge(full, rules);
    const auto& raw = cache.update(stage, {}, {}, storage, mp);
    if (done) {
      const std::size_t from = hifes::detail::settled_state(*done).all();
      INFO("frames " << n2 << ", from " << from);
      for (const bool all_dirty : {false, true}) {
        INFO("every frame dirty: " << all_dirty);
        hifes::InferenceState part = *done;
        hifes::detail::KnowledgeStart start;
        start.done = &part;
        start.from = from;
        start.filled = done_report.filled;
        const auto kr = hifes::detail::run_knowledge_in_place(
            start, raw, all_dirty ? std::vector<std::size_t>(no, 0) : cache.dirty(), rules,
            cache.position_fill());
        REQUIRE(kr.has_value());
        CHECK(start.current);
        REQUIRE(knowledge_differences(part, full).empty());
        REQUIRE(kinematic_differences(part, full).empty());
        CHECK(kr->filled == report.filled);
        // The events: those the last stage's state gave that read only frames before the start
        // kept, the others found anew (the Observer's EventCache).
        // ...and the task: the relation tracker and the carrying evidence over the final frames
        // kept (TaskCache).
        if (!all_dirty) {
          const auto whole = hifes::extract_events(full);
          const auto ev = hifes::detail::extract_events_from(part, events, start.from);
          CHECK(ev == whole);
          CHECK(task_text(hifes::detail::learn_task_from(part, ev, events.reach, stage.places(), task,
                                                         start.from)) ==
                task_text(hifes::learn_task(full, whole, stage.places())));
        }
      }
      restricted += from > 0 ? 1 : 0;
    } else {
      const auto ev = hifes::detail::extract_events_from(full, events, 0);
      (void)hifes::detail::learn_task_from(full, ev, events.reach, stage.places(), task, 0);
    }
    cache.clear_dirty();
    done = std::move(full);
    done_report = report;
    last = m;
    if (n2 == seq.frame_count()) break;
  }
  return restricted;
}
}  // namespace

TEST_CASE("knowledge from the settled frames: each stage of a stream gives the whole stage's knowledge",
          "[raw_cache][knowledge]") {
  std::size_t restricted = 0;
  for (const char* f : {"t1.csv", "t2.csv", "t3.csv", "t4.csv"}) {
    const auto seq = hifes::read_track_file(std::string(HIFES_SOURCE_DIR) + "/examples/data/" + f);
    restricted += check_knowledge_from(f, seq, 7);
    restricted += check_knowledge_from(std::string(f) + ", every frame", seq, 1);
    restricted += check_knowledge_from(std::string(f) + ", the paper's rules", seq, 5,
                                       hifes::ObserveOptions::paper().rules);
  }
  hifes::sim::PaperTaskOptions po;  // frame-outs and drop-outs
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    for (int t = 1; t <= 4; ++t)
      restricted += check_knowledge_from("T" + std::to_string(t),
                                         hifes::sim::generate(hifes::sim::paper_task(t, po), seed).track, 8);
    restricted +=
        check_knowledge_from("stack of three", hifes::sim::generate(test::stack_of_three(po), seed).track, 8);
    restricted +=
        check_knowledge_from("two carriers", hifes::sim::generate(test::two_carriers(po), seed).track, 8);
    restricted +=
        check_knowledge_from("into and out", hifes::sim::generate(test::into_and_out(po), seed).track, 8);
    restricted += check_knowledge_from("T4 carried unseen",
                                       hifes::sim::generate(test::t4_carried_unseen(po), seed).track, 8);
  }
  for (const auto& [name, seq] : hand_scenes()) {
    restricted += check_knowledge_from(name, seq, 3);
    restricted += check_knowledge_from(name, seq, 4, {}, true);
  }
  for (std::uint64_t seed = 0; seed < 2; ++seed) {
    restricted += check_knowledge_from("T2", hifes::sim::generate(hifes::sim::paper_task(2, po), seed).track,
                                       9, {}, true);
  }
  CHECK(restricted > 100);
}
