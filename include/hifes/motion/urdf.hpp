// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Optional: a Chain between two named links of any URDF file, through urdfdom
/// (Debian's liburdfdom-dev). Include it only where urdfdom is installed, and link urdfdom.

#include <hifes/errors.hpp>
#include <hifes/motion/kinematics.hpp>

#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <string>
#include <vector>

namespace hifes {

/// @brief The chain from link @p root to link @p tip of the URDF model in @p xml.
///
/// Revolute, prismatic and fixed joints keep their origin, axis and limits; a continuous joint
/// gets the limits [-1e6, 1e6] rad (unbounded in practice). Floating and planar joints are refused.
/// @throws InvalidArgument if the text does not parse, a link is unknown, or tip is not below root.
[[nodiscard]] inline Chain<double> chain_from_urdf(const std::string& xml, const std::string& root,
                                                   const std::string& tip) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model) detail::fail_precondition("chain_from_urdf", "the URDF text does not parse");
  if (!model->getLink(root)) detail::fail_precondition("chain_from_urdf", "unknown root link '" + root + "'");
  urdf::LinkConstSharedPtr link = model->getLink(tip);
  if (!link) detail::fail_precondition("chain_from_urdf", "unknown tip link '" + tip + "'");
  std::vector<Joint<double>> joints;
  while (link->name != root) {
    const urdf::JointSharedPtr& uj = link->parent_joint;
    if (!uj) detail::fail_precondition("chain_from_urdf", "link '" + tip + "' is not below '" + root + "'");
    Joint<double> j;
    j.name = uj->name;
    const auto& o = uj->parent_to_joint_origin_transform;
    j.xyz = Eigen::Vector3d(o.position.x, o.position.y, o.position.z);
    double r = 0, p = 0, y = 0;
    o.rotation.getRPY(r, p, y);
    j.rpy = Eigen::Vector3d(r, p, y);
    j.rotation = Eigen::Quaterniond(o.rotation.w, o.rotation.x, o.rotation.y, o.rotation.z);  // exact
    j.axis = Eigen::Vector3d(uj->axis.x, uj->axis.y, uj->axis.z);
    switch (uj->type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::PRISMATIC:
        j.type = uj->type == urdf::Joint::REVOLUTE ? JointType::Revolute : JointType::Prismatic;
        if (!uj->limits) detail::fail_precondition("chain_from_urdf", "joint '" + j.name + "' has no limits");
        j.lower = uj->limits->lower;
        j.upper = uj->limits->upper;
        break;
      case urdf::Joint::CONTINUOUS:
        j.type = JointType::Revolute;
        j.lower = -1e6;
        j.upper = 1e6;
        break;
      case urdf::Joint::FIXED: j.type = JointType::Fixed; break;
      default: detail::fail_precondition("chain_from_urdf", "joint '" + j.name + "' is floating or planar");
    }
    joints.push_back(j);
    link = model->getLink(uj->parent_link_name);
    if (!link) detail::fail_precondition("chain_from_urdf", "joint '" + j.name + "' has no parent link");
  }
  std::reverse(joints.begin(), joints.end());
  return Chain<double>(root, tip, joints);
}

}  // namespace hifes
