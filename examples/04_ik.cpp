// SPDX-License-Identifier: BSD-3-Clause
// 04: forward and inverse kinematics of Aero's right arm.
// Take a configuration, compute where the grasp frame is, then ask IK to find joints for that
// pose from the (singular) zero pose; the answer respects every joint limit.
#include <hifes/motion/aero.hpp>
#include <hifes/motion/ik.hpp>

#include <iostream>

int main() {
  const auto arm = hifes::aero_arm(hifes::Arm::Right, hifes::Tip::Grasp);
  Eigen::VectorXd q(8);
  q << -0.6, -0.4, 0.5, -1.3, 0.8, 0.05, 0.6, -0.5;
  const Eigen::Isometry3d target = arm.forward(q);
  std::cout << "target position (body_link): " << target.translation().transpose() << '\n';
  const auto r = hifes::solve_ik(arm, target, Eigen::VectorXd::Zero(8));
  std::cout << hifes::to_string(r.status) << " after " << r.iterations << " iterations, position error "
            << r.position_error << " m, rotation error " << r.rotation_error
            << " rad\njoints: " << r.q.transpose() << '\n';
  return r.ok() && arm.within_limits(r.q) ? 0 : 1;
}
