// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Stage umbrella: the demonstration generator (namespace hifes::sim): scenarios, scripts and the
/// paper tasks.

#include <hifes/sim/demonstration.hpp>
#include <hifes/sim/paper_tasks.hpp>
#include <hifes/sim/script_io.hpp>
