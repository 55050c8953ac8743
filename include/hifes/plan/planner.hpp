// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief A minimum-action STRIPS planner: bounded canonical grounding, A* with an admissible
/// heuristic, duplicate detection and symmetry reduction; a plan validator; and a breadth-first
/// search for checking. docs/planning.md states the limits and the proofs.
///
/// Grounding is canonical (objects, facts and actions in name order), so nothing depends on the
/// order of the input; its work is counted and refused over GroundingLimits. Goal facts that can
/// never hold, or never together, make the task unsolvable before search.
///
/// Heuristic: the maximum of h^max and, on hifes's tidying domain (TaskStructure::Tidy), the tidy
/// bound (detail::TidyBound: the pick-ups and releases each item still needs plus the trips its
/// arrivals force, exact on the tidying families); on other domains a landmark heuristic. Its
/// fact landmarks for a state s (sets of facts false in s of which one must become true) come by
/// regression from the goal: each goal fact false in s; for a landmark F, each precondition c
/// shared by all achievers of F and false in s; and the set of one false non-shared precondition
/// chosen per achiever of F. Each F gives the action landmark "the achievers of F" (less those
/// that need a fact false in s which only actions needing F can add: they cannot come first); a
/// goal fact true in s that every action of one of those landmarks deletes must be achieved
/// again, which gives the landmark of its achievers too. Every plan from s contains an action of
/// each, so splitting each action's cost equally among the landmarks that contain it gives an
/// admissible sum (Karpas & Domshlak 2009), and so does the count of a set of pairwise-disjoint
/// landmarks (picked greedily, smallest first); the larger of the two is used.
///
/// Symmetry: objects that can be swapped without changing the initial state (static facts
/// included) or the goal are interchangeable. States are hashed by a colour refinement that
/// forgets which of the interchangeable objects is which, and two states are merged only after a
/// check that an explicit permutation maps one onto the other, so the reduction is exact and the
/// plan found is optimal. The search stores concrete states, so the plan needs no mapping back.
///
/// Ties: among equal f, the lower h first, then the state generated last. The search stops at a
/// budget of time, memory and expansions (PlannerOptions) and then reports what it proved.

#include <hifes/plan/grounding.hpp>
#include <hifes/plan/heuristics.hpp>
#include <hifes/plan/search.hpp>
#include <hifes/plan/validate.hpp>
