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
#include <hifes/infer/events.hpp>
#include <hifes/infer/extensions.hpp>
#include <hifes/infer/gate.hpp>
#include <hifes/infer/goals.hpp>
#include <hifes/infer/knowledge.hpp>
#include <hifes/track/names.hpp>
#include <hifes/infer/observe.hpp>
#include <hifes/infer/parameters.hpp>
#include <hifes/infer/raw_state.hpp>
#include <hifes/report/write.hpp>
#include <hifes/sim/demonstration.hpp>
#include <hifes/sim/paper_tasks.hpp>
#include <hifes/sim/script_io.hpp>
#include <hifes/infer/state_variables.hpp>
#include <hifes/report/timeline_svg.hpp>
#include <hifes/track/io.hpp>
#include <hifes/track/sequence.hpp>
#include <hifes/version.hpp>
