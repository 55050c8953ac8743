// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The Aero arm chains (body_link -> r_hand_link / l_hand_link, 8 revolute joints, and the
/// fixed grasp frames), with the numbers taken verbatim from aero.urdf (typeFCESy).

#include <hifes/detail/extern_template.hpp>
#include <hifes/errors.hpp>
#include <hifes/motion/kinematics.hpp>

#include <string>
#include <vector>

namespace hifes {

/// @brief Aero's right or left arm.
enum class Arm : std::uint8_t { Right, Left };
/// @brief The chain's tip: the hand link, or the fixed grasp frame `*_eef_grasp_link`.
enum class Tip : std::uint8_t { Hand, Grasp };

/// @brief The Aero arm chain from body_link to the hand (or grasp) frame.
template <typename Scalar = double>
[[nodiscard]] Chain<Scalar> aero_arm(Arm arm, Tip tip = Tip::Hand) {
  using V = Eigen::Matrix<Scalar, 3, 1>;
  const bool r = arm == Arm::Right;
  const std::string s = r ? "r_" : "l_";
  const auto rev = [&](const char* name, V xyz, V axis, double lo, double hi) {
    Joint<Scalar> j;
    j.name = s + name;
    j.type = JointType::Revolute;
    j.xyz = xyz;
    j.axis = axis;
    j.lower = static_cast<Scalar>(lo);
    j.upper = static_cast<Scalar>(hi);
    return j;
  };
  const auto S = [](double x) { return static_cast<Scalar>(x); };
  std::vector<Joint<Scalar>> js;
  if (r) {
    js.push_back(rev("shoulder_p_joint", V(S(-0.01815), S(-0.1342), S(0.3049)),
                     V(0, S(0.984808), S(0.173648)), -1.535, 0.261));
    js.push_back(rev("shoulder_r_joint", V(0, S(-0.059778), S(0.028046)), V(1, 0, 0), -1.5707, 0));
    js.push_back(rev("shoulder_y_joint", V(0, S(0.010), S(-0.127)), V(0, 0, 1), -0.785398, 1.5707));
    js.push_back(rev("elbow_joint", V(S(0.035), 0, S(-0.1625)), V(0, 1, 0), -3.0, 0));
    js.push_back(rev("wrist_y_joint", V(S(-0.035), 0, S(-0.070)), V(0, 0, 1), -1.5707, 1.5707));
    js.push_back(rev("wrist_p_joint", V(0, 0, S(-0.1955)), V(0, 1, 0), -0.087, 0.087));
    js.push_back(rev("wrist_r_joint", V(0, 0, 0), V(1, 0, 0), -0.436, 1.484));
    js.push_back(rev("hand_y_joint", V(0, 0, S(-0.04)), V(0, 0, 1), -2.0, 2.0));
  } else {
    js.push_back(rev("shoulder_p_joint", V(S(-0.01815), S(0.1342), S(0.3049)),
                     V(0, S(0.984808), S(-0.173648)), -1.535, 0.261));
    js.push_back(rev("shoulder_r_joint", V(0, S(0.05978), S(0.028046)), V(1, 0, 0), 0, 1.5707));
    js.push_back(rev("shoulder_y_joint", V(0, S(-0.010), S(-0.127)), V(0, 0, 1), -1.5707, 0.785398));
    js.push_back(rev("elbow_joint", V(S(0.035), 0, S(-0.1625)), V(0, 1, 0), -3.0, 0));
    js.push_back(rev("wrist_y_joint", V(S(-0.035), 0, S(-0.070)), V(0, 0, 1), -1.5707, 1.5707));
    js.push_back(rev("wrist_p_joint", V(0, 0, S(-0.1955)), V(0, 1, 0), -0.087, 0.087));
    js.push_back(rev("wrist_r_joint", V(0, 0, 0), V(1, 0, 0), -1.484, 0.436));
    js.push_back(rev("hand_y_joint", V(0, 0, S(-0.04)), V(0, 0, 1), -2.0, 2.0));
  }
  std::string tip_name = s + "hand_link";
  if (tip == Tip::Grasp) {
    Joint<Scalar> g;
    g.name = s + "eef_grasp_joint";
    g.type = JointType::Fixed;
    g.xyz = V(0, S(r ? 0.03 : -0.03), S(-0.08));
    g.rpy = V(0, S(1.5708), 0);
    js.push_back(g);
    tip_name = s + "eef_grasp_link";
  }
  return Chain<Scalar>("body_link", tip_name, js);
}

/// @brief Aero's head camera chain, body_link -> camera_optical_frame (arm_chain.md, head
/// section): neck_y (z), neck_p (y, positive looks down), neck_r (x), then the fixed
/// camera_setting (0 0.035 0.09, pitched 0.15 rad down) and camera_optical (z forward, x right,
/// y down). Three movable joints, in that order.
template <typename Scalar = double>
[[nodiscard]] Chain<Scalar> aero_head_camera() {
  using V = Eigen::Matrix<Scalar, 3, 1>;
  const auto S = [](double x) { return static_cast<Scalar>(x); };
  const auto joint = [](const char* name, JointType type, V xyz, V rpy, V axis, double lo, double hi) {
    Joint<Scalar> j;
    j.name = name;
    j.type = type;
    j.xyz = xyz;
    j.rpy = rpy;
    j.axis = axis;
    j.lower = static_cast<Scalar>(lo);
    j.upper = static_cast<Scalar>(hi);
    return j;
  };
  std::vector<Joint<Scalar>> js;
  js.push_back(
      joint("neck_y_joint", JointType::Revolute, V(0, 0, S(0.3535)), V::Zero(), V::UnitZ(), -2.09, 2.09));
  js.push_back(
      joint("neck_p_joint", JointType::Revolute, V(0, 0, S(0.1045)), V::Zero(), V::UnitY(), -0.262, 0.96));
  js.push_back(joint("neck_r_joint", JointType::Revolute, V::Zero(), V::Zero(), V::UnitX(), -0.087, 0.087));
  js.push_back(
      joint("camera_setting", JointType::Fixed, V(0, S(0.035), S(0.09)), V(0, S(0.15), 0), V::UnitZ(), 0, 0));
  js.push_back(joint("camera_optical", JointType::Fixed, V::Zero(),
                     V(S(-1.570796326795), 0, S(-1.570796326795)), V::UnitZ(), 0, 0));
  return Chain<Scalar>("body_link", "camera_optical_frame", js);
}

// The compiled mode (detail/extern_template.hpp).
HIFES_EXTERN_TEMPLATE(Chain<double> aero_arm<double>(Arm, Tip))

}  // namespace hifes
