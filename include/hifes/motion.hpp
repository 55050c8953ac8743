// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Stage umbrella: motion (namespace hifes): kinematic chains, IK, Aero's arms, the plan's arm motions
/// and batch FK/IK over text lines. `<hifes/motion/urdf.hpp>` is left out: it needs urdfdom.

#include <hifes/motion/aero.hpp>
#include <hifes/motion/ik.hpp>
#include <hifes/motion/kinematics.hpp>
#include <hifes/motion/motion.hpp>
#include <hifes/motion/pose_lines.hpp>
