// SPDX-License-Identifier: BSD-3-Clause
#include "helpers.hpp"
#include "scenarios.hpp"

#include <hifes/motion/motion.hpp>
#include <hifes/plan/tidy_problem.hpp>
#include <hifes/sim/demonstration.hpp>
#include <hifes/sim/paper_tasks.hpp>

#include <functional>
#include <map>
#include <random>

namespace {

struct WithMotion {
  hifes::ObserveResult r;
  hifes::plan::Task task;
  hifes::plan::PlanResult plan;
  hifes::MotionScene scene;
  hifes::MotionPlan motion;
};

WithMotion reproduce_with_motion(const test::Seq& seq, hifes::Hands hands) {
  WithMotion out;
  out.r = hifes::observe(seq);
  hifes::ReproduceOptions ro;
  ro.hands = hands;
  out.task = hifes::plan::ground(hifes::tidy_domain(),
                                 hifes::tidy_problem(out.r, seq, hifes::first_frame_state(out.r, seq), ro));
  out.plan = hifes::plan::astar(out.task);
  REQUIRE(out.plan.status == hifes::plan::PlanStatus::Solved);
  out.scene = hifes::motion_scene(out.r, seq);
  out.motion = hifes::plan_motion(out.task, out.plan.plan, out.scene);
  return out;
}

/// Every promise of plan_motion() on one reproduction: the number of steps, one arm from grasp to
/// release, every waypoint solved, within limits and at its target by FK (in body_link and, through
/// the base pose, in the world), the base clear of every place and within the lifter's range.
void check_executable(const WithMotion& x, const std::string& what) {
  INFO(what);
  std::size_t handling = 0;
  for (auto a : x.plan.plan) handling += x.task.actions[a].name != "move";
  REQUIRE(x.motion.steps.size() == handling);
  std::map<std::string, hifes::Arm> held;
  const hifes::MotionOptions opt;
  for (const auto& m : x.motion.steps) {
    INFO(m.action << ": " << m.reason);
    CHECK(m.reachable());
    if (m.kind == hifes::StepKind::Pick) {
      CHECK(held.count(m.object) == 0);
      held[m.object] = m.arm;
    } else {
      REQUIRE(held.count(m.object) == 1);
      CHECK(held[m.object] == m.arm);  // released by the arm that grasped it
      held.erase(m.object);
    }
    if (const auto named = hifes::detail::named_arm(x.task.actions[x.plan.plan[m.step]].args.at(2)))
      CHECK(*named == m.arm);
    CHECK(m.base.height >= hifes::AeroBase::body_min() - 1e-12);
    CHECK(m.base.height <= hifes::AeroBase::body_max() + 1e-12);
    const auto* place = x.scene.place(m.place);
    REQUIRE(place != nullptr);
    CHECK(hifes::detail::clear_of_places(m.base, x.scene, *place, opt));
    REQUIRE(m.waypoints.size() == 3);
    CHECK(m.waypoints[0].world.translation().z() > m.waypoints[1].world.translation().z());
    CHECK(m.waypoints[2].world.translation().z() > m.waypoints[1].world.translation().z());
    const auto chain = hifes::aero_arm(m.arm, hifes::Tip::Grasp);
    const Eigen::Isometry3d world_T_body = m.base.body(opt.floor_z);
    for (const auto& w : m.waypoints) {
      REQUIRE(w.ik.ok());
      CHECK(chain.within_limits(w.ik.q));
      const Eigen::Isometry3d T = chain.forward(w.ik.q);
      CHECK((T.translation() - w.body.translation()).norm() < 1e-5);
      CHECK(Eigen::AngleAxisd(T.linear().transpose() * w.body.linear()).angle() < 1e-4);
      const Eigen::Isometry3d W = world_T_body * T;
      CHECK((W.translation() - w.world.translation()).norm() < 1e-5);
      CHECK(Eigen::AngleAxisd(W.linear().transpose() * w.world.linear()).angle() < 1e-4);
      // approach from above: the grasp frame's x axis (its approach axis) points down in the world
      CHECK(W.linear().col(0).z() < -0.999);
    }
  }
  CHECK(held.empty());
}

void check_kind(const std::string& name,
                const std::function<hifes::sim::Script(const hifes::sim::PaperTaskOptions&)>& make) {
  int plans = 0;
  const int seeds = test::sweep_seeds();  // 20; the sanitizer build runs fewer
  for (std::uint64_t seed = 0; seed < static_cast<std::uint64_t>(seeds); ++seed) {
    const auto d = hifes::sim::generate(make({}), seed);
    for (auto hands : {hifes::Hands::OneObject, hifes::Hands::TwoObjects}) {
      const auto x = reproduce_with_motion(d.track, hands);
      check_executable(x, name + " seed " + std::to_string(seed) +
                              (hands == hifes::Hands::TwoObjects ? " two hands" : ""));
      ++plans;
    }
  }
  CHECK(plans == 2 * seeds);
}

}  // namespace

TEST_CASE("motion: T1 and T2, 20 seeds, one and two hands: one arm per held object, every waypoint reached",
          "[motion]") {
  for (int t : {1, 2})
    check_kind("T" + std::to_string(t), [t](const auto& o) { return hifes::sim::paper_task(t, o); });
}

TEST_CASE("motion: T3 and T4, 20 seeds, one and two hands: one arm per held object, every waypoint reached",
          "[motion]") {
  for (int t : {3, 4})
    check_kind("T" + std::to_string(t), [t](const auto& o) { return hifes::sim::paper_task(t, o); });
}

TEST_CASE("motion: a stack of three and two carriers, 20 seeds: every waypoint reached", "[motion]") {
  check_kind("stack of three", test::stack_of_three);
  check_kind("two carriers", test::two_carriers);
}

TEST_CASE("motion: into and out, 20 seeds: every waypoint reached", "[motion]") {
  check_kind("into and out", test::into_and_out);
}

TEST_CASE("motion: the shipped demonstrations, with the arm on the object's side", "[motion]") {
  for (const char* file : {"t1.csv", "t2.csv", "t3.csv", "t4.csv"}) {
    const auto seq = hifes::read_track_file(std::string(HIFES_SOURCE_DIR) + "/examples/data/" + file);
    const auto x = reproduce_with_motion(seq, hifes::Hands::OneObject);
    check_executable(x, file);
    // The first pick uses the arm on the object's side as seen from where the robot starts.
    const auto& first = x.motion.steps.front();
    const auto* o = x.scene.object(first.object);
    REQUIRE(o != nullptr);
    CHECK(first.arm == (o->start.y() < 0 ? hifes::Arm::Right : hifes::Arm::Left));
  }
}

TEST_CASE("motion: a hand-written scene with a low table, a tall box and a shelf to the right", "[motion]") {
  // Other heights, sizes and sides than the generator's: a coffee table at 0.45 m (region from
  // 0.42), a 20 cm box, a cube, and a shelf at y < 0 at 0.85 m.
  std::ostringstream text;
  text << "# hifes-track 1\n# place low 0.3 -0.4 0.42 1.0 0.4 0.8\n# place rack 0.2 -1.6 0.82 0.8 -0.9 "
          "1.2\ntime,object,recognized,x,y,z\n";
  const auto row = [&](double t, const char* o, double x, double y, double z) {
    text << t << ',' << o << ",1," << x << ',' << y << ',' << z << '\n';
  };
  for (int f = 0; f <= 200; ++f) {
    const double t = f / 20.0;
    const double s = std::clamp((t - 2.0) / 4.0, 0.0, 1.0);  // the cube is carried from 2 s to 6 s
    row(t, "tall-box", 0.6, 0.1, 0.55);
    row(t, "cube", 0.5 + 0.1 * s, -0.2 - 1.0 * s, 0.48 + (0.87 - 0.48) * s + 0.2 * std::sin(3.14159 * s));
  }
  const auto seq = test::parse(text.str());
  const auto x = reproduce_with_motion(seq, hifes::Hands::OneObject);
  REQUIRE(x.r.goal_strings() == std::vector<std::string>{"(at cube rack)", "(at tall-box low)"});
  check_executable(x, "low table");
  // The estimated surfaces sit between the region's lower face and the lowest resting centre.
  for (const auto& p : x.scene.places) CHECK(p.surface >= p.region.min.z() - 1e-9);
  CHECK(x.scene.place("low")->surface < 0.48 - 0.01);
  CHECK(x.scene.place("rack")->surface < 0.87 - 0.01);
}

TEST_CASE("motion: sizes and surfaces from a stack: the dishes' half heights and the table's surface",
          "[motion]") {
  // 2 cm dishes (half height 0.01) on a table at 0.70 and a shelf at 1.00; tracker noise 2 mm.
  double worst_size = 0, worst_surface = 0, sum = 0;
  int n = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const auto d = hifes::sim::generate(test::stack_of_three({}), seed);
    const auto scene = hifes::motion_scene(hifes::observe(d.track), d.track);
    for (const auto& o : scene.objects) {
      worst_size = std::max(worst_size, std::abs(o.half_height - 0.01));
      sum += std::abs(o.half_height - 0.01);
      ++n;
    }
    worst_surface = std::max({worst_surface, std::abs(scene.place("table")->surface - 0.70),
                              std::abs(scene.place("shelf")->surface - 1.00)});
  }
  INFO("worst half height error " << worst_size << ", mean " << sum / n << ", worst surface error "
                                  << worst_surface);
  // Measured: mean 3.1 mm, worst 8.9 mm, surfaces 16.5 mm; the hidden dishes' end estimates (K5)
  // are about 1 cm high, which is where the error comes from (docs/motion.md).
  CHECK(sum / n < 0.004);
  CHECK(worst_size < 0.012);
  CHECK(worst_surface < 0.02);
}

TEST_CASE(
    "motion: every position of the shipped places up to 0.45 m in from the front edge is reachable for pick "
    "and place",
    "[motion]") {
  const auto seq = hifes::read_track_file(std::string(HIFES_SOURCE_DIR) + "/examples/data/t4.csv");
  const auto r = hifes::observe(seq);
  const auto scene = hifes::motion_scene(r, seq);
  std::mt19937_64 gen(7);  // only the bit stream is used: the same on every standard library
  const auto uniform = [&](double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(gen() >> 11) * 0x1.0p-53;
  };
  const double depth = 0.45;
  for (const auto& place : scene.places) {
    // The front edge: the side of the footprint nearest the robot's start at the world origin.
    const auto& lo = place.region.min;
    const auto& hi = place.region.max;
    const std::array<double, 4> dist = {std::abs(lo.x()), std::abs(hi.x()), std::abs(lo.y()),
                                        std::abs(hi.y())};
    const auto side = static_cast<std::size_t>(std::min_element(dist.begin(), dist.end()) - dist.begin());
    int failures = 0;
    const int samples = test::sweep_share(1000);  // per place (150 under the sanitizers)
    for (int i = 0; i < samples; ++i) {
      Eigen::Vector3d p(uniform(lo.x(), hi.x()), uniform(lo.y(), hi.y()), 0.0);
      const double in = uniform(0.0, depth);
      if (side == 0) p.x() = lo.x() + in;
      if (side == 1) p.x() = hi.x() - in;
      if (side == 2) p.y() = lo.y() + in;
      if (side == 3) p.y() = hi.y() - in;
      const auto& o = scene.objects[static_cast<std::size_t>(i) % scene.objects.size()];
      p.z() = place.surface + o.half_height;
      const Eigen::Vector3d grasp = p + Eigen::Vector3d(0, 0, std::max(0.0, o.half_height - 0.02));
      for (auto kind : {hifes::StepKind::Pick, hifes::StepKind::Place}) {
        bool ok = false;
        for (auto arm : {hifes::Arm::Right, hifes::Arm::Left}) {
          const auto m = hifes::step_motion(scene, place, kind, arm, grasp, 0.06, 0.08, std::nullopt,
                                            Eigen::VectorXd::Zero(8));
          if (!m.reachable()) continue;
          ok = true;
          const auto chain = hifes::aero_arm(arm, hifes::Tip::Grasp);
          for (const auto& w : m.waypoints) {
            CHECK(chain.within_limits(w.ik.q));
            CHECK(((m.base.body() * chain.forward(w.ik.q)).translation() - w.world.translation()).norm() <
                  1e-5);
          }
          break;
        }
        if (!ok) {
          ++failures;
          UNSCOPED_INFO(place.region.name << ": " << p.transpose()
                                          << (kind == hifes::StepKind::Pick ? " pick" : " place"));
        }
      }
    }
    CHECK(failures == 0);
  }
}

TEST_CASE("motion: an unreachable target says why: too high, too deep, through the surface", "[motion]") {
  hifes::MotionScene scene;
  scene.places.push_back({hifes::Place<double>{"deep", {0.25, -1.5, 0.65}, {2.25, 1.5, 0.95}}, 0.70});
  scene.places.push_back({hifes::Place<double>{"attic", {0.25, 2.0, 1.95}, {0.95, 2.6, 2.3}}, 2.0});
  const auto& deep = scene.places[0];
  const auto& attic = scene.places[1];
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(8);
  const auto centre = hifes::step_motion(scene, deep, hifes::StepKind::Place, hifes::Arm::Right,
                                         {1.25, 0.0, 0.72}, 0.06, 0.08, std::nullopt, zero);
  CHECK(centre.status == hifes::ReachStatus::TooDeep);
  CHECK(centre.reason.find("too far inside deep") != std::string::npos);
  const auto high = hifes::step_motion(scene, attic, hifes::StepKind::Pick, hifes::Arm::Left,
                                       {0.5, 2.2, 2.02}, 0.06, 0.08, std::nullopt, zero);
  CHECK(high.status == hifes::ReachStatus::TooHigh);
  const auto sunk = hifes::step_motion(scene, deep, hifes::StepKind::Pick, hifes::Arm::Left, {0.4, 0.0, 0.6},
                                       0.06, 0.08, std::nullopt, zero);
  CHECK(sunk.status == hifes::ReachStatus::Surface);
  for (const auto* m : {&centre, &high, &sunk}) {
    CHECK_FALSE(m->reachable());
    REQUIRE(m->waypoints.size() == 3);
    for (const auto& w : m->waypoints) CHECK_FALSE(w.ik.ok());  // no joints claimed
  }
  // A put-into whose pre-place must clear a tall box's rim (0.2 m above the place point), 0.4 m in
  // from every edge: no candidate base keeps all three points in the arm's reach, and the reason
  // says so (not "0 tried"); with a pre-place 0.06 m above, the same point is reached.
  hifes::MotionScene table;
  table.places.push_back({hifes::Place<double>{"table", {0.20, -0.60, 0.60}, {1.00, 0.60, 0.90}}, 0.69});
  const Eigen::Vector3d in_box(0.6, -0.2, 0.786);
  const auto rim = hifes::step_motion(table, table.places[0], hifes::StepKind::Place, hifes::Arm::Left,
                                      in_box, 0.20, 0.08, std::nullopt, zero);
  CHECK(rim.status == hifes::ReachStatus::NoSolution);
  CHECK(
      rim.reason ==
      "no base pose clear of the places keeps all three waypoints (0.786 to 0.986 m above the floor) within "
      "the arm's reach at a body height the lifter can take");
  CHECK(hifes::step_motion(table, table.places[0], hifes::StepKind::Place, hifes::Arm::Left, in_box, 0.06,
                           0.08, std::nullopt, zero)
            .reachable());
  // Near the edge of the same deep table it is reachable.
  const auto edge = hifes::step_motion(scene, deep, hifes::StepKind::Place, hifes::Arm::Right,
                                       {0.45, 0.0, 0.72}, 0.06, 0.08, std::nullopt, zero);
  CHECK(edge.reachable());
}

TEST_CASE("motion: the base stays where it is when the next step is reachable from there", "[motion]") {
  const auto seq = hifes::read_track_file(std::string(HIFES_SOURCE_DIR) + "/examples/data/t4.csv");
  const auto x = reproduce_with_motion(seq, hifes::Hands::OneObject);
  const auto scene = x.scene;
  const auto& table = *scene.place("table");
  const auto first =
      hifes::step_motion(scene, table, hifes::StepKind::Pick, hifes::Arm::Right, {0.5, -0.2, 0.73}, 0.06,
                         0.08, std::nullopt, Eigen::VectorXd::Zero(8));
  REQUIRE(first.reachable());
  // 3 cm away: no base motion needed
  const auto next =
      hifes::step_motion(scene, table, hifes::StepKind::Place, hifes::Arm::Right, {0.5, -0.17, 0.73}, 0.06,
                         0.08, first.base, first.waypoints.back().ik.q);
  REQUIRE(next.reachable());
  CHECK(next.base == first.base);
}

TEST_CASE("motion: the lifter's height formula agrees with the URDF's leg chain", "[motion]") {
  // base_link -> ... -> body_link through ankle, ankle_mimic, knee, knee_mimic (arm_chain.md, the
  // mobile base table), the mimics at -ankle and -knee, ankle = -knee = θ.
  using J = hifes::Joint<double>;
  const auto joint = [](const char* n, hifes::JointType t, Eigen::Vector3d xyz, double lo, double hi) {
    J j;
    j.name = n;
    j.type = t;
    j.xyz = xyz;
    j.axis = Eigen::Vector3d(0, -1, 0);
    j.lower = lo;
    j.upper = hi;
    return j;
  };
  const std::vector<J> js = {joint("to_wheels", hifes::JointType::Fixed, {0, 0, 0.075 + 0.115 + 0.005}, 0, 0),
                             joint("ankle_joint", hifes::JointType::Revolute, {0, 0, 0.05}, 0, 1.5707),
                             joint("ankle_joint_mimic", hifes::JointType::Revolute, {0, 0, 0.25}, -1.5707, 0),
                             joint("knee_joint", hifes::JointType::Revolute, {0, 0, 0.12}, -1.5707, 0),
                             joint("knee_joint_mimic", hifes::JointType::Revolute, {0, 0, 0.25}, 0, 1.5707),
                             joint("to_body", hifes::JointType::Fixed, {0, 0, 0.055 + 0.010 + 0.1355}, 0, 0)};
  const hifes::Chain<double> leg("base_link", "body_link", js);
  for (double theta : {0.0, 0.3, 0.8, 1.2, 1.5707}) {
    Eigen::VectorXd q(4);
    q << theta, -theta, -theta, theta;
    const auto T = leg.forward(q);
    const double h = T.translation().z();
    CHECK(std::abs(T.translation().x()) < 1e-12);  // straight above the base
    CHECK(T.linear().isIdentity(1e-12));           // level
    CHECK(hifes::AeroBase::lifter_angle(h) == Approx(theta).margin(1e-9));
    hifes::BasePose b;
    b.height = h;
    CHECK(b.lifter() == Approx(theta).margin(1e-9));
  }
  CHECK(hifes::AeroBase::body_max() == Approx(1.0655));
  CHECK(hifes::AeroBase::body_min() == Approx(0.5655).margin(1e-4));
  CHECK_THROWS_AS(hifes::AeroBase::lifter_angle(1.2), hifes::InvalidArgument);
  CHECK_THROWS_AS(hifes::AeroBase::lifter_angle(0.5), hifes::InvalidArgument);
}

TEST_CASE(
    "motion: the wheel base stands under a place only where the option allows and the place starts high "
    "enough",
    "[motion]") {
  hifes::MotionScene scene;
  // A 2 m deep table, so that the only edge near the grasp point is the front one.
  scene.places.push_back({hifes::Place<double>{"table", {0.25, -1.0, 0.65}, {2.25, 1.0, 0.95}}, 0.70});
  scene.places.push_back({hifes::Place<double>{"floor-bin", {-1.0, -2.0, 0.0}, {-0.4, -1.4, 0.3}}, 0.0});
  const auto& table = scene.places[0];
  const Eigen::Vector3d grasp(0.67, 0.0, 0.72);  // 0.42 m in from the front edge
  hifes::MotionOptions out;
  out.base_under_places = false;
  const auto under = hifes::step_motion(scene, table, hifes::StepKind::Pick, hifes::Arm::Right, grasp, 0.06,
                                        0.08, std::nullopt, Eigen::VectorXd::Zero(8));
  REQUIRE(under.reachable());
  CHECK(hifes::detail::clear_of_places(under.base, scene, table, {}));
  CHECK_FALSE(
      hifes::detail::clear_of_places(under.base, scene, table, out));  // it does stand under the table
  const auto kept_out = hifes::step_motion(scene, table, hifes::StepKind::Pick, hifes::Arm::Right, grasp,
                                           0.06, 0.08, std::nullopt, Eigen::VectorXd::Zero(8), out);
  CHECK_FALSE(kept_out.reachable());
  // 0.45 m in: reachable standing under the table, too deep with the wheel base kept out.
  const Eigen::Vector3d deeper(0.70, 0.0, 0.72);
  CHECK(hifes::step_motion(scene, table, hifes::StepKind::Pick, hifes::Arm::Right, deeper, 0.06, 0.08,
                           std::nullopt, Eigen::VectorXd::Zero(8))
            .reachable());
  CHECK(hifes::step_motion(scene, table, hifes::StepKind::Pick, hifes::Arm::Right, deeper, 0.06, 0.08,
                           std::nullopt, Eigen::VectorXd::Zero(8), out)
            .status == hifes::ReachStatus::TooDeep);
  // A place that reaches down to the floor keeps the wheel base out whatever the option.
  hifes::BasePose on_bin;
  on_bin.x = -0.7, on_bin.y = -1.7;
  CHECK_FALSE(hifes::detail::clear_of_places(on_bin, scene, table, {}));
  hifes::BasePose beside = on_bin;
  beside.x =
      -0.7 + 0.3 + 0.02 + 0.378 + 0.01;  // facing +x, its back 0.01 m more than the clearance from the bin
  beside.yaw = 0.0;
  CHECK(hifes::detail::clear_of_places(beside, scene, table, {}));
}

TEST_CASE("motion: bad plans and scenes are refused with what is wrong", "[motion]") {
  const auto seq = hifes::read_track_file(std::string(HIFES_SOURCE_DIR) + "/examples/data/t4.csv");
  const auto x = reproduce_with_motion(seq, hifes::Hands::OneObject);
  auto scene = x.scene;
  // A release with no pick before it.
  std::vector<hifes::plan::ActionId> late(x.plan.plan.begin() + 1, x.plan.plan.end());
  CHECK_THROWS_WITH(hifes::plan_motion(x.task, late, scene),
                    Catch::Matchers::Contains("releases an object no step picked up"));
  // A scene without one of the plan's objects, or without its place.
  auto missing = scene;
  missing.objects.erase(missing.objects.begin());
  CHECK_THROWS_WITH(hifes::plan_motion(x.task, x.plan.plan, missing),
                    Catch::Matchers::Contains("no position for item"));
  auto no_place = scene;
  no_place.places.clear();
  CHECK_THROWS_WITH(hifes::plan_motion(x.task, x.plan.plan, no_place),
                    Catch::Matchers::Contains("unknown place 'table'"));
  // A target that is not a number.
  CHECK_THROWS_AS(hifes::step_motion(scene, scene.places[0], hifes::StepKind::Pick, hifes::Arm::Left,
                                     Eigen::Vector3d(std::nan(""), 0, 0.7), 0.06, 0.08, std::nullopt,
                                     Eigen::VectorXd::Zero(8)),
                  hifes::InvalidArgument);
}
