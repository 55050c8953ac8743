// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Stage umbrella: the inference (namespace hifes): parameters, the five state variables, the gate,
/// K1-K6 to a fixpoint, the events of Eq. 1-3, goals and usages, sanity warnings and observe().

#include <hifes/infer/events.hpp>
#include <hifes/infer/extensions.hpp>
#include <hifes/infer/gate.hpp>
#include <hifes/infer/goals.hpp>
#include <hifes/infer/knowledge.hpp>
#include <hifes/infer/observe.hpp>
#include <hifes/infer/observer.hpp>
#include <hifes/infer/parameters.hpp>
#include <hifes/infer/raw_state.hpp>
#include <hifes/infer/sanity.hpp>
#include <hifes/infer/state_variables.hpp>
