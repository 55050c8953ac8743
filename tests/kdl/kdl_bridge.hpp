// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Builds a KDL chain from a hifes chain the way kdl_parser turns URDF joints into segments:
// Segment(Joint(origin.p, origin.M * axis), origin), so KDL is an independent FK of the same URDF.
#include <hifes/motion/kinematics.hpp>

#include <kdl/chain.hpp>
#include <kdl/frames.hpp>

inline KDL::Chain to_kdl(const hifes::Chain<double>& c) {
  KDL::Chain k;
  for (const auto& j : c.joints()) {
    const KDL::Frame origin(KDL::Rotation::RPY(j.rpy.x(), j.rpy.y(), j.rpy.z()),
                            KDL::Vector(j.xyz.x(), j.xyz.y(), j.xyz.z()));
    if (j.type == hifes::JointType::Fixed) {
      k.addSegment(KDL::Segment(j.name, KDL::Joint(j.name, KDL::Joint::None), origin));
    } else {
      const KDL::Vector axis = origin.M * KDL::Vector(j.axis.x(), j.axis.y(), j.axis.z());
      k.addSegment(KDL::Segment(
          j.name,
          KDL::Joint(j.name, origin.p, axis,
                     j.type == hifes::JointType::Revolute ? KDL::Joint::RotAxis : KDL::Joint::TransAxis),
          origin));
    }
  }
  return k;
}
