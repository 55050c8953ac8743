// SPDX-License-Identifier: BSD-3-Clause
// The online observer releasing its history (ObserverOptions::release_history): the same reports,
// at the same frames, as an observer that keeps everything; at the end observe()'s events, task,
// warnings and gate report, and its state on every frame still held; and the frames held stay
// bounded on a stream that goes on. The tests build with HIFES_CHECK_FRAMES: a read of a released
// frame aborts.
#include "hand_tracks.hpp"
#include "helpers.hpp"
#include "online_streams.hpp"
#include "scenarios.hpp"

#include <hifes/infer/observer.hpp>
#include <hifes/sim/paper_tasks.hpp>

#include <sstream>

namespace {

std::vector<hifes::Observation<double>> history_frame(const test::Seq& seq, std::size_t n) {
  const auto f = seq.frame(n);
  return {f.begin(), f.end()};
}

std::string relation_text(const hifes::Relation& r) {
  std::ostringstream o;
  o << static_cast<int>(r.kind) << " " << r.object << " " << r.carrier << " " << r.start_frame << "-"
    << (r.end_frame ? static_cast<long>(*r.end_frame) : -1L) << " carried "
    << (r.carried_frame ? static_cast<long>(*r.carried_frame) : -1L) << (r.transient ? " transient" : "")
    << (r.initial ? " initial" : "") << (r.covered ? " covered" : "") << " rise " << r.rise << "; ";
  return o.str();
}

// Everything of a result but its state and knowledge report, as text.
std::string outcome_text(const hifes::ObserveResult& r) {
  std::ostringstream o;
  for (const auto& e : r.events)
    o << hifes::to_string(e.type) << " " << e.object << " " << (e.other ? static_cast<long>(*e.other) : -1L)
      << " " << e.frame << "; ";
  o << "\n";
  for (const auto& x : r.task.relations) o << relation_text(x);
  o << "\n";
  for (const auto& u : r.task.usages)
    o << hifes::to_string(u.kind) << " " << u.object << " " << u.relation << " " << u.frame << "; ";
  o << "\n";
  for (const auto& g : r.goal_strings()) o << g << " ";
  for (const auto k : r.task.unplaced) o << "unplaced " << k << " ";
  o << "\n";
  for (const auto& w : r.warnings) o << static_cast<int>(w.code) << " " << w.message << "\n";
  for (const auto& d : r.gate.dropped)
    o << "dropped " << d.object << " " << d.frame << " " << static_cast<int>(d.rule) << " " << d.position.x()
      << "; ";
  return o.str();
}

// The frames of @p got's state from its first frame on that differ from @p want's: values and
// sources of every state variable, occluders, estimates.
std::string held_differences(const hifes::InferenceState& got, const hifes::InferenceState& want) {
  std::ostringstream out;
  if (got.frame_count() != want.frame_count()) return "frame counts differ";
  const std::size_t f = got.first_frame();
  for (std::size_t k = 0; k < want.object_count(); ++k) {
    const auto &a = got.states.object(k), &b = want.states.object(k);
    for (std::size_t n = f; n < want.frame_count(); ++n) {
      if (a.recognizability[n] != b.recognizability[n] || a.movement[n] != b.movement[n] ||
          a.movement.source(n) != b.movement.source(n) || got.occluder[k][n] != want.occluder[k][n] ||
          !test::same_position(got.estimate(k, n), want.estimate(k, n)) ||
          !(got.estimate_origin(k, n) == want.estimate_origin(k, n)))
        out << "object " << k << " at frame " << n << "; ";
    }
  }
  for (std::size_t i = 0; i < want.states.stored_pair_count(); ++i) {
    const auto& q = want.states.stored_at(i);
    const auto p = got.states.pair(q.pair.first, q.pair.second);
    for (std::size_t n = f; n < want.frame_count(); ++n) {
      if (p.distance[n] != q.distance[n] || p.distance.source(n) != q.distance.source(n) ||
          p.hierarchy[n] != q.hierarchy[n] || p.hierarchy.source(n) != q.hierarchy.source(n) ||
          p.co_movement[n] != q.co_movement[n] || p.co_movement.source(n) != q.co_movement.source(n))
        out << "pair " << q.pair.first << "-" << q.pair.second << " at frame " << n << "; ";
    }
  }
  return out.str().substr(0, 600);
}

struct HistoryRun {
  std::size_t released = 0;   // the first frame held at the end
  std::size_t most_held = 0;  // the most frames held after an evaluation
};

// Streams @p seq through two observers, one releasing its history, and checks that they report
// the same at every push, and observe() at the end.
HistoryRun check_release(const std::string& name, const test::Seq& seq, hifes::ObserverOptions options = {}) {
  INFO(name);
  hifes::ObserverOptions released = options;
  released.release_history = true;
  hifes::Observer<double> keep(seq.header(), options), drop(seq.header(), released);
  HistoryRun run;
  for (std::size_t n = 0; n < seq.frame_count(); ++n) {
    const auto f = history_frame(seq, n);
    const auto a = keep.push(seq.time(n), f);
    const auto b = drop.push(seq.time(n), f);
    INFO("frame " << n);
    REQUIRE(a == b);
    REQUIRE(keep.relations().size() == drop.relations().size());
    REQUIRE(keep.usages().size() == drop.usages().size());
    REQUIRE(keep.goal_frame() == drop.goal_frame());
    REQUIRE(keep.settled_frame() == drop.settled_frame());
    run.most_held = std::max(run.most_held, n + 1 - drop.first_held_frame());
  }
  (void)keep.finish();
  (void)drop.finish();
  const auto fin = hifes::observe(seq, options.observe);
  CHECK(keep.events() == drop.events());
  for (std::size_t i = 0; i < keep.relations().size(); ++i) {
    const auto &x = keep.relations()[i], &y = drop.relations()[i];
    CHECK(relation_text(x.relation) == relation_text(y.relation));
    CHECK(x.certain_at == y.certain_at);
    CHECK(x.ended_at == y.ended_at);
  }
  for (std::size_t i = 0; i < keep.usages().size(); ++i) {
    CHECK(keep.usages()[i].certain_at == drop.usages()[i].certain_at);
    CHECK(keep.usages()[i].usage.kind == drop.usages()[i].usage.kind);
  }
  CHECK(outcome_text(drop.result()) == outcome_text(fin));
  CHECK(held_differences(drop.result().state, fin.state).empty());
  CHECK(drop.result().state.first_frame() == drop.first_held_frame());
  CHECK(drop.result().knowledge.filled == fin.knowledge.filled);
  run.released = drop.first_held_frame();
  return run;
}

}  // namespace

TEST_CASE("online with release_history: every demonstration reports as keeping all and ends as observe()",
          "[observer][history]") {
  std::size_t released = 0, streams = 0;
  for (const auto& [name, seq] :
       test::online_demonstrations(static_cast<std::uint64_t>(test::sweep_share(20)))) {
    released += check_release(name, seq).released > 0;
    ++streams;
  }
  WARN("history released in " << released << " of " << streams << " streams");
}

TEST_CASE("online with release_history: hand-written and shipped tracks, every frame and the paper's method",
          "[observer][history]") {
  for (auto bring : {test::Bring::On, test::Bring::Over, test::Bring::Into}) {
    for (double hz : {2.0, 15.0, 30.0}) {
      for (const bool lift_off : {false, true}) {
        test::HandScene sc;
        sc.hz = hz;
        sc.bring = bring;
        sc.dropped = 4;
        sc.miss_at_stop = true;
        sc.visible_fraction = bring == test::Bring::Into;
        sc.lift_off = lift_off && bring != test::Bring::Into;
        (void)check_release("hand scene at " + std::to_string(hz) + " Hz", test::hand_track(sc));
        sc.lower = "zz-lower";
        sc.upper = "aa-upper";
        (void)check_release("hand scene, names swapped", test::hand_track(sc));
      }
    }
  }
  for (const std::size_t n : {std::size_t{3}, std::size_t{4}}) {
    test::StackScene st;
    st.carry = n == 4;
    std::vector<std::string> names;
    for (std::size_t i = 0; i < n; ++i) names.push_back("dish-" + std::to_string(i));
    (void)check_release("a stack of " + std::to_string(n), test::stack_track(names, st));
  }
  for (const auto& st : test::shipped_streams()) (void)check_release(st.name, st.track, st.options);
}

TEST_CASE("online with release_history: the frames held stay bounded while the stream goes on",
          "[observer][history]") {
  // Dishes stacked, carried and unstacked in turn for ten minutes, beside objects that stand
  // apart, missed 2 % of their frames (test::crowd_session()): every hiding ends.
  const auto seq = test::crowd_session(4, 6, 600.0);
  const auto run = check_release("ten minutes", seq);
  // At 30 Hz: a few rule windows, each round (9 s) and one release step.
  CHECK(run.most_held < 3000);
  CHECK(run.released + 3000 > seq.frame_count());
  WARN("held at most " << run.most_held << " of " << seq.frame_count() << " frames");
}

TEST_CASE("online with release_history: a crowd missed somewhere at every frame stays bounded",
          "[observer][history]") {
  // Two minutes of a room with 40 objects standing apart, each missed a fifth of its frames (1-3
  // frames at a time): about eight are unseen at any frame, hardly a frame has none. An unseen run
  // that ended before anything reads does not hold the history (it held it all: each run sent the
  // release to the frame before it, and that frame lay in another run).
  const auto crowd = test::crowd_session(4, 40, 120.0);
  const std::size_t still_from = crowd.object_count() - 40;
  test::Seq seq = crowd.header();
  std::size_t unseen = 0, clear = 0;
  std::vector<std::size_t> missed_until(crowd.object_count(), 0);  // per object: missed before it
  for (std::size_t n = 0; n < crowd.frame_count(); ++n) {
    auto row = history_frame(crowd, n);
    std::size_t here = 0;
    for (std::size_t k = still_from; k < row.size(); ++k) {
      const std::uint64_t i = 977 * n + 13 * k;
      // a run of 1-3 missed frames begins at a tenth of the frames
      if (n >= missed_until[k] && test::hand_noise(i) > 0.8) missed_until[k] = n + 1 + i % 3;
      if (n < missed_until[k] || !row[k].recognized) row[k] = hifes::Observation<double>::unseen(), ++here;
    }
    unseen += here;
    clear += here == 0;
    seq.append_frame(crowd.time(n), row);
  }
  INFO("unseen " << unseen << " of " << 40 * seq.frame_count() << ", frames with none " << clear);
  REQUIRE(unseen > 6 * seq.frame_count());  // more than six a frame
  REQUIRE(clear < seq.frame_count() / 1000);
  const auto run = check_release("a crowd often missed", seq);
  CHECK(run.most_held < 1000);
  CHECK(run.released + 1000 > seq.frame_count());
}

TEST_CASE("online with release_history: an object out of view for a minute, filled whole when it is back",
          "[observer][history]") {
  // The knowledge goes on in place past the cup's vanishing and fills its minute unseen when it
  // is seen again (Settled::reset): the same reports, state and values filled as keeping all.
  for (const int back : {0, 1, 2}) {
    for (const bool blink : {false, true})
      (void)check_release("away for a minute, " + std::to_string(back) + (blink ? ", blink" : ""),
                          test::away_for_a_minute(back, blink));
  }
  // Seen again, the mug lowers the knowledge's start to where it vanished: the slow-motion scans
  // of the others go on from their final frames (they started anew, from released frames).
  (void)check_release("a bowl on a plate, a mug away", test::bowl_on_plate_mug_away());
}

// @p seq, then @p frames more of its last frame at 30 Hz, 1 mm of noise on what is seen: a scene
// left as it is.
test::Seq left_as_is(const test::Seq& seq, std::size_t frames) {
  test::Seq out = seq.header();
  for (std::size_t f = 0; f < seq.frame_count(); ++f) out.append_frame(seq.time(f), history_frame(seq, f));
  const auto last = history_frame(seq, seq.frame_count() - 1);
  for (std::size_t f = 0; f < frames; ++f) {
    auto row = last;
    for (std::size_t k = 0; k < row.size(); ++k) {
      if (row[k].recognized) row[k].position.x() += 0.001 * test::hand_noise(31 * f + k);
    }
    out.append_frame(seq.time(seq.frame_count() - 1) + static_cast<double>(f + 1) / 30.0, row);
  }
  return out;
}

TEST_CASE("online with release_history: what stays hidden for good, then minutes at rest, holds no history",
          "[observer][history]") {
  // A dish on a dish, in both object orders, and a toy put into a box that is carried to the
  // shelf (hand-written), then five minutes more of the same view at 30 Hz: K4, K5 and the settled
  // scan read the hidden runs from where they began, from what release kept of them
  // (InferenceState::ReleasedUnseen, ReleasedOneWay).
  std::vector<std::pair<std::string, test::Seq>> scenes;
  for (const bool reversed : {false, true}) {
    test::StackScene st;
    if (reversed) st.order = {1, 0};
    scenes.emplace_back(std::string("a dish on a dish") + (reversed ? ", reversed" : ""),
                        test::stack_track({"dish-0", "dish-1"}, st));
  }
  test::HandScene box;
  box.bring = test::Bring::Into;
  box.visible_fraction = true;
  scenes.emplace_back("a toy in a box, carried", test::hand_track(box));
  for (const auto& [name, scene] : scenes) {
    const auto seq = left_as_is(scene, 9000);
    const auto run = check_release(name, seq);
    CHECK(run.released > scene.frame_count());  // past the hidings
    CHECK(run.most_held < 3000);
  }
  // Three and four dishes: the middle ones hidden under the next one while it still comes to rest,
  // with no s_M there (K5 fills from where the front is still); K5 gives the ones below nothing
  // there whatever follows, so that does not hold the history either.
  for (const std::size_t n : {std::size_t{3}, std::size_t{4}}) {
    std::vector<std::string> names;
    for (std::size_t i = 0; i < n; ++i) names.push_back("dish-" + std::to_string(i));
    const auto stack = test::stack_track(names, test::StackScene{});
    const auto run = check_release(std::to_string(n) + " dishes", left_as_is(stack, 3000));
    CHECK(run.released > stack.frame_count());
  }
}

TEST_CASE("online with release_history: what holds the history, and what is refused", "[observer][history]") {
  hifes::ObserverOptions o;
  o.release_history = true;
  // An object never seen holds all of it (K6 reads from the first frame until it appears).
  test::Seq never({"seen", "unseen"});
  for (int n = 0; n < 3000; ++n)
    never.append_frame(
        0.1 * n, {hifes::Observation<double>::seen({0.1, 0.2, 0.7}), hifes::Observation<double>::unseen()});
  hifes::Observer<double> all(never.header(), o);
  for (std::size_t n = 0; n < never.frame_count(); ++n)
    (void)all.push(never.time(n), history_frame(never, n));
  CHECK(all.first_held_frame() == 0);
  // Not with strict.
  hifes::ObserverOptions strict = o;
  strict.observe.strict = true;
  CHECK_THROWS_WITH(hifes::Observer<double>(never.header(), strict),
                    Catch::Contains("release_history cannot go with strict"));
}
