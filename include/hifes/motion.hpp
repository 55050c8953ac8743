// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Joint targets for a plan: for each HOLD, PLACE, PLACE-ON-OBJ and PUT-INTO-OBJ (and their
/// variants), the pre-grasp, grasp and lift poses above the object and Aero's IK joints for them.
///
/// Base pose at a place (documented in docs/motion.md): body_link stands base_back metres behind
/// the middle of the place region (in x, facing +x) at its middle in y, body_above metres above
/// the region's lower face (the lifter sets the height). Targets are expressed in body_link. The
/// arm is the one on the target's side (right for y < 0). The grasp orientation is the grasp
/// frame's at the zero pose (approach pointing down) turned about the vertical by the first of
/// 0, ±0.5, ±1.0, ±1.5 rad that IK reaches; an unreachable pose is reported as such.

#include <hifes/aero.hpp>
#include <hifes/ik.hpp>
#include <hifes/planner.hpp>
#include <hifes/track_sequence.hpp>

#include <map>
#include <string>
#include <vector>

namespace hifes {

/// @brief Options of plan_motion().
struct MotionOptions {
  double base_back = 0.32;   ///< m behind the place's middle
  double body_above = 0.30;  ///< m above the place's lower face
  double grasp_above = 0.02; ///< grasp point above the object's centre
  double pregrasp = 0.06;    ///< pre-grasp above the grasp point
  double lift = 0.08;        ///< lift above the grasp point
  IkOptions ik;
};

/// @brief One pose of a step and its IK answer.
struct Waypoint {
  std::string name;           ///< "pre-grasp", "grasp" or "lift"
  Eigen::Vector3d world;      ///< grasp point, world frame
  Eigen::Isometry3d body;     ///< target pose of the grasp frame, body_link frame
  IkResult<double> ik;        ///< joints (chain order) when ik.ok()
};

/// @brief The motion of one plan step that handles an object.
struct StepMotion {
  std::size_t step = 0;  ///< index into the plan
  std::string action;    ///< the ground action, "(hold aero dish-green arm table)"
  std::string object, place;
  Arm arm = Arm::Right;
  std::vector<Waypoint> waypoints;
  [[nodiscard]] bool reachable() const {
    for (const auto& w : waypoints)
      if (!w.ik.ok()) return false;
    return true;
  }
};

/// @brief The body_link pose (world frame) when the robot stands at @p place.
[[nodiscard]] inline Eigen::Isometry3d body_pose_at(const Place<double>& place, const MotionOptions& opt = {}) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d mid = 0.5 * (place.min + place.max);
  T.translation() = Eigen::Vector3d(mid.x() - opt.base_back, mid.y(), place.min.z() + opt.body_above);
  return T;
}

/// @brief Joint targets for every object-handling step of @p plan.
/// @param task the grounded task the plan was found for
/// @param plan the plan's actions, in order
/// @param places the place regions (the robot stands at each place to work there)
/// @param opt base pose, approach heights and IK settings
/// @param start world positions of the items at the start (e.g. the first frame's estimates)
/// @param learned world positions where the demonstration left them (used for PLACE at their place)
/// @throws InvalidArgument on an unknown place or item.
[[nodiscard]] inline std::vector<StepMotion> plan_motion(const plan::Task& task, const std::vector<plan::ActionId>& plan,
                                                         const std::vector<Place<double>>& places,
                                                         std::map<std::string, Eigen::Vector3d> start,
                                                         const std::map<std::string, Eigen::Vector3d>& learned,
                                                         const MotionOptions& opt = {}) {
  const auto place_of = [&](const std::string& n) -> const Place<double>& {
    for (const auto& p : places)
      if (p.name == n) return p;
    detail::fail_precondition("plan_motion", "unknown place '" + n + "'");
  };
  const auto pos = [&](const std::string& o) -> Eigen::Vector3d& {
    const auto it = start.find(o);
    if (it == start.end()) detail::fail_precondition("plan_motion", "no position for item '" + o + "'");
    return it->second;
  };
  const Chain<double> chains[2][1] = {{aero_arm<double>(Arm::Right, Tip::Grasp)}, {aero_arm<double>(Arm::Left, Tip::Grasp)}};
  const Eigen::Isometry3d down = chains[0][0].forward(Eigen::VectorXd::Zero(8));  // approach pointing down
  std::map<std::string, std::string> carrier;  // rider -> carrier, as the plan builds them
  std::vector<StepMotion> out;
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const auto& a = task.actions[plan[i]];
    if (a.name == "move") continue;
    StepMotion m;
    m.step = i;
    m.action = a.text();
    m.object = a.args.at(1);
    m.place = a.args.back();
    const auto& place = place_of(m.place);
    Eigen::Vector3d target;
    if (a.name == "hold" || a.name == "take-from-obj" || a.name == "take-out-of-obj") {
      target = pos(m.object);
      carrier.erase(m.object);
    } else if (a.name == "place") {
      const auto it = learned.find(m.object);
      target = it != learned.end() && place.contains(it->second)
                   ? it->second
                   : Eigen::Vector3d(0.5 * (place.min.x() + place.max.x()), 0.5 * (place.min.y() + place.max.y()), place.min.z() + 0.03);
    } else if (a.name == "place-on-obj" || a.name == "place-on-mat") {
      target = pos(a.args.at(3)) + Eigen::Vector3d(0, 0, 0.02);
      carrier[m.object] = a.args.at(3);
    } else {  // put-into-obj, put-into-storage
      target = pos(a.args.at(3));
      carrier[m.object] = a.args.at(3);
    }
    // The object (and what rides on or in it) is now at the target.
    if (a.name.rfind("hold", 0) != 0 && a.name.rfind("take", 0) != 0) {
      const Eigen::Vector3d shift = target - pos(m.object);
      pos(m.object) = target;
      for (bool moved = true; moved;) {  // riders of riders
        moved = false;
        for (const auto& [rider, c] : carrier) {
          if (c == m.object && rider != m.object) {
            pos(rider) += shift;
          }
        }
      }
    }
    const Eigen::Isometry3d world_T_body = body_pose_at(place, opt);
    const Eigen::Vector3d grasp = target + Eigen::Vector3d(0, 0, opt.grasp_above);
    const Eigen::Vector3d body_grasp = world_T_body.inverse() * grasp;
    m.arm = body_grasp.y() < 0 ? Arm::Right : Arm::Left;
    const auto& chain = chains[m.arm == Arm::Right ? 0 : 1][0];
    Eigen::VectorXd seed = Eigen::VectorXd::Zero(8);
    const double heights[3] = {opt.pregrasp, 0.0, opt.lift};
    const char* names[3] = {"pre-grasp", "grasp", "lift"};
    for (int k = 0; k < 3; ++k) {
      Waypoint w;
      w.name = names[k];
      w.world = grasp + Eigen::Vector3d(0, 0, heights[k]);
      // Dishes, toys and boxes are grasped from above; the turn about the vertical is free, so
      // a few turns are tried in a fixed order and the first reachable one is kept.
      for (const double yaw : {0.0, 0.5, -0.5, 1.0, -1.0, 1.5, -1.5}) {
        w.body = Eigen::Isometry3d(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())) * down;
        w.body.translation() = world_T_body.inverse() * w.world;
        w.ik = solve_ik(chain, w.body, seed, opt.ik);
        if (w.ik.ok()) break;
      }
      if (w.ik.ok()) seed = w.ik.q;  // the next waypoint starts from this one
      m.waypoints.push_back(w);
    }
    out.push_back(m);
  }
  return out;
}

}  // namespace hifes
