// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Stage umbrella: writers of an observation (namespace hifes): JSON, text, the explanation, the state
/// table and the timeline SVG.

#include <hifes/report/states.hpp>
#include <hifes/report/timeline_svg.hpp>
#include <hifes/report/write.hpp>
