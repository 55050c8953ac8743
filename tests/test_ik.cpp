// SPDX-License-Identifier: BSD-3-Clause
#include "helpers.hpp"

#include <hifes/detail/random.hpp>
#include <hifes/motion/aero.hpp>
#include <hifes/motion/ik.hpp>

TEST_CASE("IK on 10,000 reachable Aero targets from the zero seed: >= 99.5 % within 1e-5 m and 1e-4 rad",
          "[ik]") {
  for (auto arm : {hifes::Arm::Right, hifes::Arm::Left}) {
    const auto c = hifes::aero_arm(arm, hifes::Tip::Grasp);
    hifes::detail::Rng rng(42);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(8);
    int ok = 0, claimed = 0;
    const int n = test::sweep_share(5000);  // per arm: 10,000 in all (1,500 under the sanitizers)
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd q(8);
      for (int j = 0; j < 8; ++j) q[j] = static_cast<double>(rng.uniform(c.lower()[j], c.upper()[j]));
      const auto target = c.forward(q);
      const auto r = hifes::solve_ik(c, target, zero);
      REQUIRE(c.within_limits(r.q));  // always, converged or not: no slack
      const auto T = c.forward(r.q);
      const double pe = (T.translation() - target.translation()).norm();
      const double re = Eigen::AngleAxisd(Eigen::Matrix3d(target.linear() * T.linear().transpose())).angle();
      if (r.ok()) {
        ++claimed;
        CHECK(pe < 1e-5);  // an ok is never wrong
        CHECK(re < 1e-4);
        CHECK(std::abs(pe - r.position_error) < 1e-12);
      }
      ok += pe < 1e-5 && re < 1e-4;
    }
    INFO((arm == hifes::Arm::Right ? "right" : "left") << ": " << ok << " of " << n);
    CHECK(ok >= n * 995 / 1000);
    // ok() is claimed only below the solver's own tolerances (1e-6 m, 1e-5 rad), ten times
    // tighter than this test's bound: an answer between the two is right but not claimed.
    CHECK(claimed <= ok);
    CHECK(claimed >= n * 995 / 1000);
  }
}

TEST_CASE("position-only IK reaches positions with the orientation free", "[ik]") {
  const auto c = hifes::aero_arm(hifes::Arm::Right, hifes::Tip::Grasp);
  hifes::detail::Rng rng(3);
  int ok = 0;
  for (int i = 0; i < 500; ++i) {
    Eigen::VectorXd q(8);
    for (int j = 0; j < 8; ++j) q[j] = static_cast<double>(rng.uniform(c.lower()[j], c.upper()[j]));
    const Eigen::Vector3d p = c.forward(q).translation();
    const auto r = hifes::solve_ik_position(c, p, Eigen::VectorXd::Zero(8));
    ok += r.ok() && (c.forward(r.q).translation() - p).norm() < 1e-5;
    CHECK(r.rotation_error == 0.0);
  }
  CHECK(ok >= 498);
}

TEST_CASE("IK is deterministic for a seed and bounded by its budgets", "[ik]") {
  const auto c = hifes::aero_arm(hifes::Arm::Left);
  Eigen::VectorXd q(8);
  q << -0.8, 0.7, -0.4, -1.2, 0.3, 0.05, 0.2, 1.0;
  const auto target = c.forward(q);
  hifes::IkOptions opt;
  opt.seed = 99;
  const auto a = hifes::solve_ik(c, target, Eigen::VectorXd::Zero(8), opt);
  const auto b = hifes::solve_ik(c, target, Eigen::VectorXd::Zero(8), opt);
  CHECK(a.q == b.q);
  CHECK(a.iterations == b.iterations);
  // An unreachable target: fail within the iteration budget, joints in limits, never ok.
  auto far = target;
  far.translation() += Eigen::Vector3d(2.0, 0, 0);
  opt.max_iterations = 500;
  opt.time_budget_s = 0;
  const auto f = hifes::solve_ik(c, far, Eigen::VectorXd::Zero(8), opt);
  CHECK_FALSE(f.ok());
  CHECK(f.status == hifes::IkStatus::MaxIterations);
  CHECK(f.iterations <= 501);
  CHECK(c.within_limits(f.q));
  CHECK(f.position_error > 1.0);
  // A seed given: a seed at the answer converges at once.
  const auto s = hifes::solve_ik(c, target, q);
  CHECK(s.ok());
  CHECK(s.iterations == 0);
}

TEST_CASE("IK rejects bad input clearly", "[ik][errors]") {
  const auto c = hifes::aero_arm(hifes::Arm::Right);
  const auto T = c.forward(Eigen::VectorXd::Zero(8));
  CHECK_THROWS_AS(hifes::solve_ik(c, T, Eigen::VectorXd::Zero(7)), hifes::InvalidArgument);
  CHECK_THROWS_AS(hifes::solve_ik(c, T, Eigen::VectorXd::Constant(8, std::nan(""))), hifes::InvalidArgument);
  auto bad = T;
  bad.translation().x() = std::nan("");
  CHECK_THROWS_AS(hifes::solve_ik(c, bad, Eigen::VectorXd::Zero(8)), hifes::InvalidArgument);
  auto skew = T;
  skew.linear()(0, 0) = 2.0;
  CHECK_THROWS_AS(hifes::solve_ik(c, skew, Eigen::VectorXd::Zero(8)), hifes::InvalidArgument);
}
