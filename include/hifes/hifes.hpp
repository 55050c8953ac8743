// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Umbrella header: all of hifes that needs nothing beyond Eigen, one stage umbrella per
/// folder (docs/style.md, "Layout"). `<hifes/motion/urdf.hpp>` is left out: it needs urdfdom.
///
/// Hi-Fes (Nagahama & Yamazaki): learn a task's goals and the objects' usages from a tracked
/// demonstration, even while objects are hidden. Frames and units: positions in metres in the
/// track's frame, times in seconds; see docs/algorithm.md for the state machine. A program that
/// only observes compiles faster with `<hifes/track.hpp>` and `<hifes/infer.hpp>` alone.

#include <hifes/errors.hpp>
#include <hifes/input.hpp>
#include <hifes/version.hpp>

#include <hifes/infer.hpp>
#include <hifes/motion.hpp>
#include <hifes/perception.hpp>
#include <hifes/plan.hpp>
#include <hifes/report.hpp>
#include <hifes/reproduce.hpp>
#include <hifes/sim.hpp>
#include <hifes/track.hpp>
