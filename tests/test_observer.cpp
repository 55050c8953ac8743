// SPDX-License-Identifier: BSD-3-Clause
// The online observer (infer/observer.hpp): frames pushed one at a time give, at the end,
// exactly observe() on the whole stream; every event is reported once, never taken back; and
// the state before the settled frame is already the final one at every evaluation.
#include "hand_tracks.hpp"
#include "helpers.hpp"
#include "scenarios.hpp"

#include <hifes/infer/observer.hpp>
#include <hifes/report/write.hpp>
#include <hifes/sim/paper_tasks.hpp>

#include <sstream>

namespace {

using Observer = hifes::Observer<double>;

test::Seq header_of(const test::Seq& seq) { return seq.header(); }

std::vector<hifes::Observation<double>> frame_of(const test::Seq& seq, std::size_t n) {
  const auto f = seq.frame(n);
  return {f.begin(), f.end()};
}

std::string json_of(const hifes::ObserveResult& r) {
  std::ostringstream o;
  hifes::write_json(o, r);
  return o.str();
}

bool same_estimate(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return ((a.array() == b.array()) || (a.array().isNaN() && b.array().isNaN())).all();
}

// The values of the prefix's state that @p settled says are final and that differ from the
// final state's: every object's s_R and occluder, and (before its movement bound) s_M and
// estimate; every pair the final state stores: S_D and S_H, and (before both objects' movement
// bounds) S_C; values and sources. Empty when they agree.
std::string settled_differences(const hifes::InferenceState& now, const hifes::InferenceState& fin,
                                const hifes::Settled& settled) {
  std::ostringstream out;
  const std::size_t f = settled.frame;
  for (std::size_t k = 0; k < fin.object_count(); ++k) {
    const auto &a = now.states.object(k), &b = fin.states.object(k);
    const std::size_t fm = std::min(f, settled.movement[k]);
    for (std::size_t n = 0; n < f; ++n) {
      if (a.recognizability[n] != b.recognizability[n])
        out << "object " << k << " s_R at frame " << n << "; ";
      if (now.occluder[k][n] != fin.occluder[k][n])
        out << "object " << k << " occluder at frame " << n << "; ";
      if (n >= fm) continue;
      if (a.movement[n] != b.movement[n] || a.movement.source(n) != b.movement.source(n))
        out << "object " << k << " s_M at frame " << n << "; ";
      if (!same_estimate(now.estimate(k, n), fin.estimate(k, n)) ||
          !(now.estimate_origin(k, n) == fin.estimate_origin(k, n)))
        out << "object " << k << " estimate at frame " << n << "; ";
    }
  }
  for (std::size_t i = 0; i < fin.states.stored_pair_count(); ++i) {
    const auto& q = fin.states.stored_at(i);
    const auto p = now.states.pair(q.pair.first, q.pair.second);
    const std::size_t fm = std::min({f, settled.movement[q.pair.first], settled.movement[q.pair.second]});
    for (std::size_t n = 0; n < f; ++n) {
      if (p.distance[n] != q.distance[n] || p.distance.source(n) != q.distance.source(n) ||
          p.hierarchy[n] != q.hierarchy[n] || p.hierarchy.source(n) != q.hierarchy.source(n) ||
          (n < fm &&
           (p.co_movement[n] != q.co_movement[n] || p.co_movement.source(n) != q.co_movement.source(n))))
        out << "pair " << q.pair.first << "-" << q.pair.second << " at frame " << n << "; ";
    }
  }
  return out.str().substr(0, 600);
}

struct Streamed {
  std::size_t reported_early = 0;  // events reported before finish()
  double max_latency = 0.0;        // of those (s)
};

// Streams @p seq through an Observer with @p options and checks it against observe().
Streamed check_online(const std::string& name, const test::Seq& seq, hifes::ObserverOptions options = {}) {
  INFO(name);
  const auto fin = hifes::observe(seq, options.observe);
  Observer obs(header_of(seq), options);
  Streamed st;
  std::size_t evaluations = 0;
  for (std::size_t n = 0; n < seq.frame_count(); ++n) {
    const auto got = obs.push(seq.time(n), frame_of(seq, n));
    for (const auto& c : got) {
      INFO("frame " << n << ": " << hifes::to_string(c.event.type) << " of " << c.event.object << " at "
                    << c.event.frame);
      CHECK(c.certain_at == n);
      CHECK(c.event.frame <= n);
      // reported as certain: it is an event of the whole stream
      CHECK(std::find(fin.events.begin(), fin.events.end(), c.event) != fin.events.end());
      st.max_latency = std::max(st.max_latency, c.latency());
    }
    st.reported_early += got.size();
    if (obs.evaluations() != evaluations) {
      evaluations = obs.evaluations();
      CHECK(obs.settled().frame <= n + 1);
      const std::string diff = settled_differences(obs.result().state, fin.state, obs.settled());
      INFO("evaluation at frame " << n << ", settled " << obs.settled().frame << " (all "
                                  << obs.settled_frame() << ")");
      CHECK(diff.empty());
    }
  }
  (void)obs.finish();
  CHECK(obs.finished());
  CHECK(obs.settled_frame() == seq.frame_count());
  const auto& r = obs.result();
  CHECK(r.events == fin.events);
  CHECK(r.goal_strings() == fin.goal_strings());
  CHECK(r.usage_strings() == fin.usage_strings());
  CHECK(r.state.states == fin.state.states);
  CHECK(r.knowledge.filled == fin.knowledge.filled);
  CHECK(json_of(r) == json_of(fin));
  // Every event reported exactly once.
  std::vector<hifes::Event> reported;
  for (const auto& c : obs.events()) reported.push_back(c.event);
  CHECK(reported.size() == fin.events.size());
  for (const auto& e : fin.events) CHECK(std::count(reported.begin(), reported.end(), e) == 1);
  return st;
}

std::vector<std::pair<std::string, test::Seq>> demonstrations(std::uint64_t seeds) {
  std::vector<std::pair<std::string, test::Seq>> out;
  hifes::sim::PaperTaskOptions po;  // frame-outs and drop-outs
  for (std::uint64_t seed = 0; seed < seeds; ++seed) {
    for (int t = 1; t <= 4; ++t) {
      out.emplace_back("T" + std::to_string(t) + " seed " + std::to_string(seed),
                       hifes::sim::generate(hifes::sim::paper_task(t, po), seed).track);
    }
    const std::pair<const char*, hifes::sim::Script (*)(const hifes::sim::PaperTaskOptions&)> kinds[] = {
        {"stack of three", test::stack_of_three},
        {"two carriers", test::two_carriers},
        {"passing by", test::passing_by},
        {"into and out", test::into_and_out},
        {"T4 carried unseen", test::t4_carried_unseen}};
    for (const auto& [kind, make] : kinds)
      out.emplace_back(std::string(kind) + " seed " + std::to_string(seed),
                       hifes::sim::generate(make(po), seed).track);
  }
  return out;
}

}  // namespace

TEST_CASE("online: every generated demonstration streamed gives observe() at the end and nothing taken back",
          "[observer][n-objects]") {
  // Every scenario kind with frame-outs and drop-outs, 50 seeds each (fewer under the sanitizers).
  std::size_t early = 0, all = 0;
  for (const auto& [name, seq] : demonstrations(static_cast<std::uint64_t>(test::sweep_share(50)))) {
    const auto st = check_online(name, seq);
    early += st.reported_early;
    all += hifes::observe(seq).events.size();
  }
  // Most events are known before the stream ends.
  CHECK(early * 2 > all);
  WARN("reported early " << early << " of " << all);
}

TEST_CASE("online: the hand-written scenes and the shipped tracks streamed give observe()", "[observer]") {
  for (auto bring : {test::Bring::On, test::Bring::Over, test::Bring::Into}) {
    for (double hz : {2.0, 7.0, 15.0, 30.0}) {
      for (int drop : {0, 4}) {
        test::HandScene sc;
        sc.hz = hz;
        sc.bring = bring;
        sc.dropped = drop;
        sc.visible_fraction = bring == test::Bring::Into;
        sc.miss_at_stop = drop > 0;
        (void)check_online(
            "hand scene at " + std::to_string(hz) + " Hz, " + std::to_string(drop) + " dropped",
            test::hand_track(sc));
        sc.lower = "zz-lower";  // the other object order
        sc.upper = "aa-upper";
        (void)check_online("hand scene, names swapped", test::hand_track(sc));
      }
    }
  }
  for (const char* f : {"t1.csv", "t2.csv", "t3.csv", "t4.csv"}) {
    const auto seq = hifes::read_track_file(std::string(HIFES_SOURCE_DIR) + "/examples/data/" + f);
    (void)check_online(f, seq);
    hifes::ObserverOptions every_frame;
    every_frame.period = 0.0;
    (void)check_online(std::string(f) + ", every frame", seq, every_frame);
    hifes::ObserverOptions paper;
    paper.observe = hifes::ObserveOptions::paper();
    (void)check_online(std::string(f) + ", the paper's method", seq, paper);
  }
  (void)check_online("long session", hifes::sim::generate(test::long_session(8, 60.0), 2).track);
}

TEST_CASE("online: a put-on and a put-into are reported within seconds, while the demonstration goes on",
          "[observer]") {
  // T2 (the orange dish put on the green one, which it hides) and T4 (the penguin put into the
  // box): reported while the demonstration goes on, the rules' windows after it, although the
  // object below or inside stays hidden to the end (K5 tells it keeps still while the top or
  // the box does, and moves with it once that has moved more than a_disp).
  for (const auto& [file, type] : {std::pair<const char*, hifes::EventType>{"t2.csv", hifes::EventType::Load},
                                   {"t4.csv", hifes::EventType::Box}}) {
    INFO(file);
    const auto seq = hifes::read_track_file(std::string(HIFES_SOURCE_DIR) + "/examples/data/" + file);
    Observer obs(header_of(seq));
    std::optional<hifes::CertainEvent> found;
    for (std::size_t n = 0; n < seq.frame_count(); ++n) {
      for (const auto& c : obs.push(seq.time(n), frame_of(seq, n)))
        if (c.event.type == type) found = c;
    }
    REQUIRE(found);
    CHECK(found->certain_at + 1 < seq.frame_count());
    CHECK(found->latency() > 0.0);
    CHECK(found->latency() < 4.0);
    (void)obs.finish();
  }
}

TEST_CASE("online: bad frames and calls are refused and leave the observer as it was", "[observer][errors]") {
  test::Seq h({"cup", "box"});
  Observer obs(h);
  CHECK_THROWS_AS(obs.finish(), hifes::InvalidArgument);  // no frame yet
  const auto seen = hifes::Observation<double>::seen({0.1, 0.2, 0.7});
  const auto unseen = hifes::Observation<double>::unseen();
  (void)obs.push(0.0, {seen, seen});
  CHECK_THROWS_WITH(obs.push(0.0, {seen, seen}), Catch::Contains("time"));  // not after the last
  CHECK_THROWS_WITH(obs.push(0.1, {seen}), Catch::Contains("2"));           // one per object
  const auto nan = hifes::Observation<double>::seen({std::nan(""), 0.0, 0.0});
  CHECK_THROWS_AS(obs.push(0.1, {nan, seen}), hifes::InvalidArgument);
  CHECK(obs.track().frame_count() == 1);
  (void)obs.push(0.1, {seen, unseen});
  CHECK(obs.track().frame_count() == 2);
  (void)obs.finish();
  CHECK_THROWS_WITH(obs.push(0.2, {seen, seen}), Catch::Contains("ended"));
  CHECK_THROWS_WITH(obs.finish(), Catch::Contains("ended"));
  hifes::ObserverOptions bad;
  bad.period = -1.0;
  CHECK_THROWS_WITH(Observer(h, bad), Catch::Contains("period"));
  bad.period = std::nan("");
  CHECK_THROWS_AS(Observer(h, bad), hifes::InvalidArgument);
}

TEST_CASE("online: an object out of view holds back its own events until it is seen again", "[observer]") {
  // A cup slides 0.3 m (2-4 s), rests, is lifted out of view at 6 s and put down 0.35 m away,
  // seen again from 11 s; a plate stands apart. K4 can tell that the cup moved while unseen
  // only once it is seen again, so its start at 6 s waits for that; its first stop does not.
  test::Seq seq({"cup", "plate"});
  using Obs = hifes::Observation<double>;
  for (int i = 0; i <= 16 * 15; ++i) {
    const double t = i / 15.0;
    const double s = std::clamp((t - 2.0) / 2.0, 0.0, 1.0);
    Eigen::Vector3d cup(0.3 * s, 0.0, 0.75);
    if (t >= 11.0) cup = Eigen::Vector3d(0.6, 0.2, 0.75);
    cup += Eigen::Vector3d(0.001 * test::hand_noise(2 * static_cast<std::uint64_t>(i)), 0.0, 0.0);
    const bool seen = t < 6.0 || t >= 11.0;
    seq.append_frame(t, {seen ? Obs::seen(cup) : Obs::unseen(), Obs::seen({1.0, 1.0, 0.75})});
  }
  (void)check_online("cup out of view", seq);
  Observer obs(header_of(seq));
  std::vector<hifes::CertainEvent> got;
  for (std::size_t n = 0; n < seq.frame_count(); ++n) {
    for (const auto& c : obs.push(seq.time(n), frame_of(seq, n))) got.push_back(c);
  }
  for (const auto& c : obs.finish()) got.push_back(c);
  bool first_stop = false, later_start = false;
  for (const auto& c : got) {
    if (c.event.object != 0) continue;
    INFO(hifes::to_string(c.event.type)
         << " at " << c.event.time << " s, certain at " << c.certain_time << " s");
    if (c.event.type == hifes::EventType::Stop && c.event.time < 5.0) {
      first_stop = true;
      CHECK(c.certain_time < 11.0);  // known while the cup is out of view
    }
    if (c.event.type == hifes::EventType::Start && c.event.time > 5.0) {
      later_start = true;
      CHECK(c.certain_time >= 11.0);                // not before the cup is seen again
      CHECK(c.certain_at + 1 < seq.frame_count());  // but before the stream ends
    }
  }
  CHECK(first_stop);
  CHECK(later_start);
}
