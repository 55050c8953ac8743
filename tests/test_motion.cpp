// SPDX-License-Identifier: BSD-3-Clause
#include "helpers.hpp"

#include <hifes/motion.hpp>
#include <hifes/reproduce.hpp>

TEST_CASE("every object-handling step of R1, R2, R4 gets pre-grasp, grasp and lift targets", "[motion]") {
  for (const char* file : {"t1.csv", "t2.csv", "t4.csv"}) {
    INFO(file);
    const auto seq = hifes::read_track_file(std::string(HIFES_SOURCE_DIR) + "/examples/data/" + file);
    const auto r = hifes::observe(seq, {hifes::parameters_for(seq), {}});
    const auto task = hifes::plan::ground(hifes::tidy_domain(), hifes::tidy_problem(r, seq, hifes::first_frame_state(r, seq)));
    const auto res = hifes::plan::astar(task);
    REQUIRE(res.status == hifes::plan::PlanStatus::Solved);
    std::map<std::string, Eigen::Vector3d> start, learned;
    for (std::size_t k = 0; k < r.objects.size(); ++k) {
      start[r.objects[k]] = r.state.estimate[k].front();
      learned[r.objects[k]] = r.state.estimate[k].back();
    }
    const auto motion = hifes::plan_motion(task, res.plan, seq.places(), start, learned);
    std::size_t handling = 0;
    for (auto a : res.plan) handling += task.actions[a].name != "move";
    CHECK(motion.size() == handling);
    int reached = 0, total = 0;
    for (const auto& m : motion) {
      REQUIRE(m.waypoints.size() == 3);
      CHECK(m.waypoints[0].world.z() > m.waypoints[1].world.z());  // pre-grasp above the grasp
      CHECK(m.waypoints[2].world.z() > m.waypoints[1].world.z());  // lift above the grasp
      const auto chain = hifes::aero_arm(m.arm, hifes::Tip::Grasp);
      for (const auto& w : m.waypoints) {
        ++total;
        if (!w.ik.ok()) continue;  // reported as unreachable, with no joints claimed
        ++reached;
        CHECK(chain.within_limits(w.ik.q));
        const auto T = chain.forward(w.ik.q);
        CHECK((T.translation() - w.body.translation()).norm() < 1e-5);
      }
    }
    CHECK(reached * 10 >= total * 8);  // most of the demo's targets are in reach
  }
}

TEST_CASE("the base pose at a place is the documented one", "[motion]") {
  hifes::Place<double> shelf{"shelf", {0.3, 0.85, 0.95}, {0.95, 1.55, 1.3}};
  const auto T = hifes::body_pose_at(shelf);
  CHECK((T.translation() - Eigen::Vector3d(0.625 - 0.32, 1.2, 1.25)).norm() < 1e-12);
  CHECK(T.linear().isIdentity(1e-12));
}
