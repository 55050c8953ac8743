// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Umbrella header: the whole observation side of hifes, its reports and timelines, and
/// the demonstration generator (everything a study of the algorithm uses; docs/study.md).
/// `<hifes/all.hpp>` adds planning, motion and perception.
///
/// Hi-Fes (Nagahama & Yamazaki): learn a task's goals and the objects' usages from a tracked
/// demonstration, even while objects are hidden. Frames and units: positions in metres in the
/// track's frame, times in seconds; see docs/algorithm.md for the state machine.

#include <hifes/errors.hpp>
#include <hifes/events.hpp>
#include <hifes/extensions.hpp>
#include <hifes/gate.hpp>
#include <hifes/goals.hpp>
#include <hifes/knowledge.hpp>
#include <hifes/names.hpp>
#include <hifes/observe.hpp>
#include <hifes/parameters.hpp>
#include <hifes/raw_state.hpp>
#include <hifes/report.hpp>
#include <hifes/sim/demonstration.hpp>
#include <hifes/sim/paper_tasks.hpp>
#include <hifes/sim/script_io.hpp>
#include <hifes/state_variables.hpp>
#include <hifes/timeline_svg.hpp>
#include <hifes/track_io.hpp>
#include <hifes/track_sequence.hpp>
#include <hifes/version.hpp>
