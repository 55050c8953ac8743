// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Stage umbrella: planning (namespaces hifes::pddl and hifes::plan): the PDDL model, the tidying
/// domain and problem, grounding, heuristics, search and validation.

#include <hifes/plan/grounding.hpp>
#include <hifes/plan/heuristics.hpp>
#include <hifes/plan/pddl.hpp>
#include <hifes/plan/search.hpp>
#include <hifes/plan/tidy_domain.hpp>
#include <hifes/plan/tidy_problem.hpp>
#include <hifes/plan/validate.hpp>
