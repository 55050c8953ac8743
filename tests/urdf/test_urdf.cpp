// SPDX-License-Identifier: BSD-3-Clause
// The URDF loader (urdfdom) against the built-in Aero chains.
#include <hifes/detail/random.hpp>
#include <hifes/motion/aero.hpp>
#include <hifes/motion/urdf.hpp>

#include "../catch.hpp"

#include <fstream>
#include <sstream>

TEST_CASE("a chain read from aero.urdf equals the built-in Aero arm", "[kinematics][urdf]") {
  std::ifstream in(HIFES_AERO_URDF);
  REQUIRE(in);
  std::stringstream ss;
  ss << in.rdbuf();
  for (auto arm : {hifes::Arm::Right, hifes::Arm::Left}) {
    const std::string s = arm == hifes::Arm::Right ? "r_" : "l_";
    for (auto tip : {hifes::Tip::Hand, hifes::Tip::Grasp}) {
      const auto built = hifes::aero_arm(arm, tip);
      const auto read = hifes::chain_from_urdf(
          ss.str(), "body_link", s + (tip == hifes::Tip::Hand ? "hand_link" : "eef_grasp_link"));
      REQUIRE(read.dof() == 8);
      CHECK(read.lower() == built.lower());
      CHECK(read.upper() == built.upper());
      hifes::detail::Rng rng(5);
      for (int i = 0; i < 200; ++i) {
        Eigen::VectorXd q(8);
        for (int j = 0; j < 8; ++j)
          q[j] = static_cast<double>(rng.uniform(built.lower()[j], built.upper()[j]));
        CHECK((read.forward(q).matrix() - built.forward(q).matrix()).cwiseAbs().maxCoeff() < 1e-12);
      }
    }
  }
  CHECK_THROWS_AS(hifes::chain_from_urdf(ss.str(), "body_link", "no_such_link"), hifes::InvalidArgument);
  CHECK_THROWS_AS(hifes::chain_from_urdf("<robot", "a", "b"), hifes::InvalidArgument);
}
