// SPDX-License-Identifier: BSD-3-Clause
// The online observer (infer/observer.hpp): frames pushed one at a time give, at the end,
// exactly observe() on the whole stream; every event is reported once, never taken back; and
// the state before the settled frame is already the final one at every evaluation.
#include "hand_tracks.hpp"
#include "helpers.hpp"
#include "online_streams.hpp"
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
      if (!test::same_position(now.estimate(k, n), fin.estimate(k, n)) ||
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

// The relation of @p fin with @p r's identity (start, kind, objects, cover, initial), if any.
const hifes::Relation* final_relation(const hifes::LearnedTask& fin, const hifes::Relation& r) {
  for (const auto& q : fin.relations) {
    if (q.start_frame == r.start_frame && q.kind == r.kind && q.object == r.object &&
        q.carrier == r.carrier && q.covered == r.covered && q.initial == r.initial)
      return &q;
  }
  return nullptr;
}

std::string goal_text(const std::vector<hifes::Goal>& goals, const std::vector<hifes::Relation>& relations) {
  std::ostringstream o;
  for (const auto& g : goals) {
    o << static_cast<int>(g.kind) << " " << g.object << " " << (g.other ? static_cast<long>(*g.other) : -1L)
      << " " << g.place;
    if (g.relation) o << " from " << relations.at(*g.relation).start_frame;
    o << "; ";
  }
  return o.str();
}

// What the observer holds certain of the task that the whole stream @p fin does not say: each
// relation begun (and its end, once ended), each usage, the goals at goal_frame().
std::string task_differences(const Observer& obs, const hifes::ObserveResult& fin, const test::Seq& seq) {
  std::ostringstream out;
  std::vector<hifes::Relation> known;
  for (const auto& cr : obs.relations()) {
    const auto& r = cr.relation;
    known.push_back(r);
    const hifes::Relation* q = final_relation(fin.task, r);
    if (q == nullptr) {
      out << "relation of " << r.object << " from " << r.start_frame << " is not final; ";
      continue;
    }
    if (r.rise != q->rise) out << "relation from " << r.start_frame << ": rise; ";
    if (cr.ended && (r.end_frame != q->end_frame || r.transient != q->transient))
      out << "relation from " << r.start_frame << ": end; ";
    if (r.carried_frame && r.carried_frame != q->carried_frame)
      out << "relation from " << r.start_frame << ": carried; ";
  }
  for (const auto& cu : obs.usages()) {
    const auto& u = cu.usage;
    bool found = false;
    for (const auto& v : fin.task.usages) {
      found = found || (v.kind == u.kind && v.object == u.object && v.frame == u.frame &&
                        final_relation(fin.task, obs.relations().at(u.relation).relation) ==
                            &fin.task.relations[v.relation]);
    }
    if (!found)
      out << "usage " << hifes::to_string(u.kind) << " of " << u.object << " at " << u.frame << "; ";
  }
  if (const auto g = obs.goal_frame()) {
    std::vector<hifes::Relation> fin_relations = fin.task.relations;
    const auto want = hifes::goals_at(fin.state, fin.task, seq.places(), *g);
    if (goal_text(obs.goals(), known) != goal_text(want, fin_relations))
      out << "goals at " << *g << ": " << goal_text(obs.goals(), known) << " against "
          << goal_text(want, fin_relations);
  }
  return out.str().substr(0, 600);
}

struct Streamed {
  std::size_t relations_early = 0, usages_early = 0;  // relations and usages known before finish()
  std::size_t reported_early = 0;                     // events reported before finish()
  double max_latency = 0.0;                           // of those (s)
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
      CHECK(task_differences(obs, fin, seq).empty());
      if (obs.goal_frame()) CHECK(*obs.goal_frame() < obs.settled_frame());
      // Certain means whatever follows: the stream might also end a little later (a
      // continuation other than this one). Everything held certain holds there too.
      // Other continuations: the camera goes blind, every object freezes where it is, or each
      // one glides off at a speed of its own (what rides on another leaves it).
      // (At every evaluation in the Release run; at every sixth under the sanitizers.)
      static const char* const futures[] = {"ended", "gone blind", "frozen", "scattered"};
      const std::size_t every = static_cast<std::size_t>(20 / test::sweep_share(20));
      for (const std::size_t more : {std::size_t{1}, std::size_t{6}, std::size_t{25}}) {
        if (evaluations % every != 0) break;
        for (const int future : {0, 1, 2, 3}) {
          if (future == 0 && n + more >= seq.frame_count()) continue;
          INFO("against the stream " << futures[future] << " " << more << " frames later");
          test::Seq other = seq.header();
          for (std::size_t m = 0; m <= n; ++m) other.append_frame(seq.time(m), frame_of(seq, m));
          const double dt = n > 0 ? seq.time(n) - seq.time(n - 1) : 0.05;
          for (std::size_t m = 1; m <= more; ++m) {
            if (future == 0) {
              other.append_frame(seq.time(n + m), frame_of(seq, n + m));
            } else {
              auto f = frame_of(seq, n);
              for (std::size_t k = 0; k < f.size(); ++k) {
                if (future == 1) f[k] = hifes::Observation<double>::unseen();
                if (future == 3 && f[k].recognized)
                  f[k].position.x() += 0.3 * static_cast<double>(k + 1) * dt * static_cast<double>(m);
              }
              other.append_frame(seq.time(n) + dt * static_cast<double>(m), f);
            }
          }
          const auto ended = hifes::observe(other, options.observe);
          CHECK(settled_differences(obs.result().state, ended.state, obs.settled()).empty());
          CHECK(task_differences(obs, ended, other).empty());
          for (const auto& c : obs.events())
            CHECK(std::find(ended.events.begin(), ended.events.end(), c.event) != ended.events.end());
        }
      }
    }
    st.relations_early += obs.changes().relations_begun.size();
    st.usages_early += obs.changes().usages.size();
  }
  (void)obs.finish();
  // At the end: the task of the whole stream, each relation and usage known once.
  CHECK(task_differences(obs, fin, seq).empty());
  CHECK(obs.relations().size() == fin.task.relations.size());
  CHECK(obs.usages().size() == fin.task.usages.size());
  for (const auto& q : fin.task.relations) {
    std::size_t same = 0;
    for (const auto& cr : obs.relations()) {
      same += final_relation(fin.task, cr.relation) == &q && cr.ended &&
              cr.relation.end_frame == q.end_frame && cr.relation.carried_frame == q.carried_frame &&
              cr.relation.transient == q.transient;
    }
    CHECK(same == 1);
  }
  CHECK(goal_text(obs.goals(), [&] {
          std::vector<hifes::Relation> v;
          for (const auto& cr : obs.relations()) v.push_back(cr.relation);
          return v;
        }()) == goal_text(fin.task.goals, fin.task.relations));
  CHECK(obs.goal_frame() == seq.frame_count() - 1);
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

}  // namespace

TEST_CASE("online: every generated demonstration streamed gives observe() at the end and nothing taken back",
          "[observer][n-objects]") {
  // Every scenario kind with frame-outs and drop-outs, 50 seeds each (fewer under the sanitizers).
  std::size_t early = 0, all = 0, relations_early = 0, relations = 0, usages_early = 0, usages = 0;
  for (const auto& [name, seq] :
       test::online_demonstrations(static_cast<std::uint64_t>(test::sweep_share(50)))) {
    const auto st = check_online(name, seq);
    const auto fin = hifes::observe(seq);
    early += st.reported_early;
    all += fin.events.size();
    relations_early += st.relations_early;
    relations += fin.task.relations.size();
    usages_early += st.usages_early;
    usages += fin.task.usages.size();
  }
  // Most events are known before the stream ends.
  CHECK(early * 2 > all);
  WARN("reported early: events " << early << " of " << all << ", relations " << relations_early << " of "
                                 << relations << ", usages " << usages_early << " of " << usages);
}

TEST_CASE("online: the hand-written scenes streamed give observe(), lifted off or carried, in both orders",
          "[observer]") {
  for (auto bring : {test::Bring::On, test::Bring::Over, test::Bring::Into}) {
    for (double hz : {2.0, 7.0, 15.0, 30.0}) {
      for (int drop : {0, 4}) {
        for (const bool lift_off : {false, true}) {
          test::HandScene sc;
          sc.hz = hz;
          sc.bring = bring;
          sc.dropped = drop;
          sc.visible_fraction = bring == test::Bring::Into;
          sc.miss_at_stop = drop > 0;
          sc.lift_off =
              lift_off && bring != test::Bring::Into;  // the upper one lifted off again: the relation ends
          (void)check_online("hand scene at " + std::to_string(hz) + " Hz, " + std::to_string(drop) +
                                 " dropped" + (sc.lift_off ? ", lifted off" : ""),
                             test::hand_track(sc));
          sc.lower = "zz-lower";  // the other object order
          sc.upper = "aa-upper";
          (void)check_online("hand scene, names swapped", test::hand_track(sc));
        }
      }
    }
  }
}

TEST_CASE("online: the shipped tracks streamed give observe(), every frame and with the paper's method",
          "[observer]") {
  for (const auto& st : test::shipped_streams()) (void)check_online(st.name, st.track, st.options);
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
    // The relation it starts, the usage it shows (as-mat, as-storage) and the goal so far with
    // it are known with it or soon after (a cover is told by the rest that follows), long
    // before the end.
    const std::string fact =
        type == hifes::EventType::Load ? "(on dish-orange dish-green)" : "(in red-penguin orange-box)";
    REQUIRE(obs.relations().size() == 1);
    CHECK(obs.relations()[0].certain_at >= found->certain_at);
    CHECK(obs.relations()[0].certain_time - found->event.time < 5.0);
    CHECK(obs.relations()[0].relation.start_frame == found->event.frame);
    CHECK_FALSE(obs.relations()[0].ended);  // it holds on (to the end)
    REQUIRE(!obs.usages().empty());
    CHECK(obs.usages()[0].usage.kind ==
          (type == hifes::EventType::Load ? hifes::UsageKind::Mat : hifes::UsageKind::Storage));
    CHECK(obs.usages()[0].certain_at == obs.relations()[0].certain_at);
    REQUIRE(obs.goal_frame());
    const auto goals = hifes::goal_strings(seq.object_names(), obs.goals());
    CHECK(std::count(goals.begin(), goals.end(), fact) == 1);
    (void)obs.finish();
    CHECK(obs.relations()[0].ended);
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

TEST_CASE("online: an object out of view for a minute holds back its own values only", "[observer]") {
  // A cup at rest is lifted out of view at 5 s and comes back at 65 s, 0.4 m away, where it was,
  // or never; a plate slides twice meanwhile, a dish stands apart. K4 decides the cup's s_M over
  // the minute only when it is seen again: until then the cup's own events wait (Settled::all()
  // stays at its vanishing), but the knowledge goes on in place from the others' settled frame
  // (Settled::knowledge) and fills the cup's run whole when it ends, as observe() does
  // (test::away_for_a_minute(); with the history released: tests/test_observer_history.cpp).
  // With a blink (missed for a frame just before it goes), its last sighting could be a blip but
  // for what came before it: the scan sees that and holds back nothing else (it held back every
  // object's values from there).
  for (const int back : {0, 1, 2, 3, 4}) {  // moved, in place, never; never and in place, with a blink
    std::size_t gone = 0, mid = 0;
    const bool blink = back > 2;
    const auto seq = test::away_for_a_minute(back == 3 ? 2 : back == 4 ? 1 : back, blink, &gone, &mid);
    const std::string name = std::string(back == 0                ? "moved"
                                         : back == 1 || back == 4 ? "in place"
                                                                  : "never back") +
                             (blink ? ", with a blink" : "");
    (void)check_online("cup out of view for a minute, " + name, seq);
    Observer obs(header_of(seq));
    double plate_started = -1.0;
    for (std::size_t n = 0; n <= mid; ++n) {
      for (const auto& c : obs.push(seq.time(n), frame_of(seq, n))) {
        if (c.event.object == 1 && c.event.type == hifes::EventType::Start && plate_started < 0.0)
          plate_started = c.certain_time;
      }
    }
    INFO(name << ": the cup vanished at frame " << gone << "; at 50 s settled " << obs.settled().frame
              << ", all " << obs.settled_frame() << ", knowledge " << obs.settled().knowledge);
    CHECK(obs.settled_frame() <= gone);               // the cup's values wait
    CHECK(obs.settled().reset[0] == gone);            // from its vanishing on
    CHECK(obs.settled().knowledge > gone + 30 * 15);  // the knowledge does not
    CHECK(plate_started > 20.0);                      // the plate's events are reported
    CHECK(plate_started < 30.0);
    // Around its return (K4 fills the minute before the knowledge's start) each evaluation's
    // result is observe() of the frames so far: the state and the values filled by each rule.
    test::Seq prefix = header_of(seq);
    for (std::size_t n = 0; n < seq.frame_count(); ++n) {
      prefix.append_frame(seq.time(n), frame_of(seq, n));
      const std::size_t evaluations = obs.evaluations();
      if (n > mid) (void)obs.push(seq.time(n), frame_of(seq, n));
      if (n <= mid || obs.evaluations() == evaluations || seq.time(n) < 64.0 || seq.time(n) > 68.0) continue;
      const auto want = hifes::observe(prefix);
      INFO("at " << seq.time(n) << " s");
      CHECK(obs.result().knowledge.filled == want.knowledge.filled);
      CHECK(obs.result().state.states == want.state.states);
      CHECK(obs.result().events == want.events);
    }
  }
}

TEST_CASE("online: a bowl put on a plate is reported while a mug missed before it left is away",
          "[observer]") {
  const auto seq = test::bowl_on_plate_mug_away();
  (void)check_online("a bowl on a plate, a mug away", seq);
  Observer obs(header_of(seq));
  double load = -1.0;
  for (std::size_t n = 0; n < seq.frame_count(); ++n) {
    for (const auto& c : obs.push(seq.time(n), frame_of(seq, n))) {
      if (c.event.type == hifes::EventType::Load && c.event.object == 1) load = c.certain_time;
    }
  }
  CHECK(load > 21.0);
  CHECK(load < 30.0);  // not at 50 s, when the mug is seen again
}

TEST_CASE("online: the per-frame tables grow by a quarter, not by doubling", "[observer]") {
  // Hundreds of tables doubling leave the allocator holes it keeps (detail/grow.hpp): an
  // Observer's tables keep at most a quarter more room than they have frames.
  const auto seq = test::crowd_session(3, 7, 90.0);
  Observer obs(header_of(seq));
  std::size_t checked = 0;
  const auto check = [&](const char* when) {
    const auto& s = obs.result().state;
    if (s.frame_count() < 64) return;
    INFO(when << ", " << s.frame_count() << " frames");
    const auto within = [](const auto& v) {
      INFO(v.size() << " used of " << v.capacity());
      CHECK(4 * v.capacity() <= 5 * v.size());
    };
    for (std::size_t k = 0; k < s.object_count(); ++k) {
      within(s.position[k]);
      within(s.occluder[k]);
      within(s.hidden_estimates[k].slot);
      within(s.states.object(k).recognizability.values());
      within(s.states.object(k).movement.sources());
    }
    ++checked;
  };
  for (std::size_t n = 0; n < seq.frame_count(); ++n) {
    (void)obs.push(seq.time(n), frame_of(seq, n));
    if (n % 97 == 0) check("pushing");
  }
  (void)obs.finish();
  check("finished");
  CHECK(checked > 20);
}
