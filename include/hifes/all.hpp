// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Umbrella header: all of hifes that needs nothing beyond Eigen: observation
/// (`<hifes/hifes.hpp>`), planning (PDDL, the tidying domain, the planner), motion (Aero's arm
/// chains, FK/IK, joint targets) and perception (images, frame directories, the tracker, the
/// renderer). `<hifes/motion/urdf.hpp>` is left out: it needs urdfdom.

#include <hifes/hifes.hpp>

#include <hifes/motion/aero.hpp>
#include <hifes/motion/ik.hpp>
#include <hifes/motion/kinematics.hpp>
#include <hifes/motion/motion.hpp>
#include <hifes/plan/pddl.hpp>
#include <hifes/perception/frame_dir.hpp>
#include <hifes/perception/image.hpp>
#include <hifes/perception/picture.hpp>
#include <hifes/perception/render.hpp>
#include <hifes/perception/tracker.hpp>
#include <hifes/plan/planner.hpp>
#include <hifes/plan/tidy_problem.hpp>
