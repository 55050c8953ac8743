// SPDX-License-Identifier: BSD-3-Clause
// FK against KDL (an independent implementation) on 1,000 random configurations per chain.
#include <hifes/detail/random.hpp>
#include <hifes/motion/aero.hpp>

#include "../catch.hpp"
#include "kdl_bridge.hpp"

#include <kdl/chainfksolverpos_recursive.hpp>

TEST_CASE("Aero FK agrees with KDL within 1e-9 m and 1e-9 rad", "[kinematics][kdl]") {
  for (auto arm : {hifes::Arm::Right, hifes::Arm::Left}) {
    for (auto tip : {hifes::Tip::Hand, hifes::Tip::Grasp}) {
      const auto c = hifes::aero_arm(arm, tip);
      const KDL::Chain k = to_kdl(c);
      REQUIRE(static_cast<int>(k.getNrOfJoints()) == c.dof());
      KDL::ChainFkSolverPos_recursive fk(k);
      hifes::detail::Rng rng(2024);
      for (int i = 0; i < 1000; ++i) {
        Eigen::VectorXd q(8);
        KDL::JntArray jq(8);
        for (int j = 0; j < 8; ++j) {
          q[j] = static_cast<double>(rng.uniform(c.lower()[j], c.upper()[j]));
          jq(static_cast<unsigned>(j)) = q[j];
        }
        KDL::Frame F;
        REQUIRE(fk.JntToCart(jq, F) >= 0);
        const auto T = c.forward(q);
        const Eigen::Vector3d p(F.p.x(), F.p.y(), F.p.z());
        Eigen::Matrix3d R;
        for (int r = 0; r < 3; ++r)
          for (int s = 0; s < 3; ++s) R(r, s) = F.M(r, s);
        CHECK((p - T.translation()).norm() < 1e-9);
        CHECK(Eigen::AngleAxisd(Eigen::Matrix3d(R * T.linear().transpose())).angle() < 1e-9);
      }
    }
  }
}
