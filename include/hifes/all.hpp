// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Umbrella header: all of hifes that needs nothing beyond Eigen: observation
/// (`<hifes/hifes.hpp>`), planning (PDDL, the tidying domain, the planner), motion (Aero's arm
/// chains, FK/IK, joint targets) and perception (images, frame directories, the tracker, the
/// renderer). `<hifes/urdf.hpp>` is left out: it needs urdfdom.

#include <hifes/hifes.hpp>

#include <hifes/aero.hpp>
#include <hifes/ik.hpp>
#include <hifes/kinematics.hpp>
#include <hifes/motion.hpp>
#include <hifes/pddl.hpp>
#include <hifes/perception/frame_dir.hpp>
#include <hifes/perception/image.hpp>
#include <hifes/perception/picture.hpp>
#include <hifes/perception/render.hpp>
#include <hifes/perception/tracker.hpp>
#include <hifes/planner.hpp>
#include <hifes/reproduce.hpp>
