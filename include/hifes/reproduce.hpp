// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The whole pipeline as one call (paper Sec. III-A, V): observe a demonstration, write
/// its learned task as a PDDL problem of the tidying domain, find the plan with the fewest
/// actions, and optionally the arm motion of every step. The command-line `hifes reproduce` is
/// this call and its writers.

#include <hifes/detail/extern_template.hpp>
#include <hifes/errors.hpp>
#include <hifes/infer/observe.hpp>
#include <hifes/input.hpp>
#include <hifes/motion/motion.hpp>
#include <hifes/plan/planner.hpp>
#include <hifes/plan/tidy_domain.hpp>
#include <hifes/plan/tidy_problem.hpp>
#include <hifes/track/sequence.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace hifes {

/// @brief Options of reproduce(): one per stage.
struct PipelineOptions {
  /// How to observe; the track's `# param` lines apply under explicit parameters, as in observe().
  ObserveOptions observe{};
  ReproduceOptions problem{};      ///< the problem: how many objects Aero holds, the robot's name
  plan::PlannerOptions planner{};  ///< the search's budget and heuristics
  bool motion = false;             ///< also plan the arm motion of every step (plan_motion())
  MotionOptions motion_options{};  ///< with motion: clearances, search bound, IK settings
};

/// @brief How far reproduce() came.
enum class PipelineStatus : std::uint8_t {
  Planned,       ///< a plan with the fewest actions was found (and its motion, with motion)
  Unplannable,   ///< a learned goal cannot be reached by the domain's actions (why_unplannable)
  Unsolvable,    ///< the search proved that no plan exists
  LimitReached,  ///< the search stopped at its budget; PlanResult::lower_bound says what it proved
};

/// @brief "planned", "unplannable", "unsolvable" or "limit reached".
[[nodiscard]] constexpr const char* to_string(PipelineStatus s) noexcept {
  switch (s) {
    case PipelineStatus::Planned: return "planned";
    case PipelineStatus::Unplannable: return "unplannable";
    case PipelineStatus::Unsolvable: return "unsolvable";
    case PipelineStatus::LimitReached: return "limit reached";
  }
  return "?";
}

/// @brief Everything reproduce() made, stage by stage.
struct Reproduction {
  PipelineStatus status = PipelineStatus::LimitReached;  ///< Planned, or why not
  ObserveResult observed;            ///< the observation (goals, usages, timelines, warnings)
  TidyState start;                   ///< the first frame's state the plan starts from
  std::string problem_pddl;          ///< the PDDL problem as written (`problem.pddl`)
  plan::Task task;                   ///< the task grounded from problem_pddl, so the plan is its plan
  plan::PlanResult search;           ///< the search's outcome and counts (empty when Unplannable)
  std::string why;                   ///< for people: why no plan (Unplannable, Unsolvable, LimitReached)
  std::optional<MotionPlan> motion;  ///< with PipelineOptions::motion, when Planned

  /// @brief True when a plan was found (and validated).
  [[nodiscard]] bool planned() const noexcept { return status == PipelineStatus::Planned; }
  /// @brief The plan's actions (ids into task.actions); empty unless Planned.
  [[nodiscard]] const std::vector<plan::ActionId>& plan() const noexcept { return search.plan; }
  /// @brief The plan in the paper's form, one "(HOLD AERO DISH-GREEN ARM TABLE)" per step.
  [[nodiscard]] std::vector<std::string> steps() const {
    std::vector<std::string> out;
    for (const auto a : search.plan) out.push_back(paper_form(task.actions[a]));
    return out;
  }
};

/// @brief Observes @p seq, writes the learned task as the tidying problem from the first frame's
/// state (first_frame_state(), tidy_problem()), grounds it from its PDDL text, searches for the
/// plan with the fewest actions (plan::astar()) and, with PipelineOptions::motion, plans the arm
/// motion of every step (plan_motion() on motion_scene()).
///
/// A plan found is checked by plan::validate() before it is returned. A negative answer is not an
/// error: Reproduction::status says which, and Reproduction::why says why.
/// @throws InvalidArgument (or ParseError, LimitError) as observe() does on a bad track, and when
///         an object lies in no place; LimitError when the grounding exceeds its limits.
/// @throws std::logic_error if the plan found does not validate (a fault of hifes, not of the input).
template <typename Scalar>
[[nodiscard]] Reproduction reproduce(const TrackSequence<Scalar>& seq, const PipelineOptions& opt = {}) {
  Reproduction r;
  r.observed = observe(seq, opt.observe);
  r.start = first_frame_state(r.observed, seq);
  const auto domain = tidy_domain();
  r.problem_pddl = pddl::to_pddl(tidy_problem(r.observed, seq, r.start, opt.problem));
  r.task = plan::ground(domain, pddl::parse_problem(r.problem_pddl, domain, "problem.pddl"));
  if (const auto why = why_unplannable(r.task, r.observed)) {
    r.status = PipelineStatus::Unplannable;
    r.why = *why;
    return r;
  }
  r.search = plan::astar(r.task, opt.planner);
  if (r.search.status == plan::PlanStatus::Unsolvable) {
    r.status = PipelineStatus::Unsolvable;
    r.why = plan::unsolvable_reason(r.task, r.search);
    return r;
  }
  if (r.search.status == plan::PlanStatus::LimitReached) {
    r.status = PipelineStatus::LimitReached;
    r.why = plan::limit_reason(r.search);
    return r;
  }
  const auto check = plan::validate(r.task, r.search.plan);
  if (!check.valid)
    throw std::logic_error("hifes::reproduce: the plan found does not validate: " + check.message);
  r.status = PipelineStatus::Planned;
  if (opt.motion)
    r.motion = plan_motion(r.task, r.search.plan, motion_scene(r.observed, seq), opt.motion_options);
  return r;
}

/// @brief Writes the planning files of @p r into the directory @p dir (which must exist):
/// `domain.pddl` (tidy_domain_pddl()), `problem.pddl` (Reproduction::problem_pddl) and, when
/// planned, `plan.txt` in the form VAL reads (plan::write_plan()); when not, a `plan.txt` already
/// there is removed (it was another problem's). Each file is closed and checked.
/// @throws InvalidArgument naming the file when one cannot be written (or an old plan removed).
HIFES_INLINE void write_reproduction(const std::string& dir, const Reproduction& r)
#if HIFES_BODIES
{
  write_file(dir + "/domain.pddl", [](std::ostream& o) { o << tidy_domain_pddl(); });
  write_file(dir + "/problem.pddl", [&](std::ostream& o) { o << r.problem_pddl; });
  const std::string plan_file = dir + "/plan.txt";
  if (r.planned()) {
    write_file(plan_file, [&](std::ostream& o) { plan::write_plan(o, r.task, r.plan()); });
  } else {
    // An earlier run's plan is not this problem's.
    std::error_code ec;
    std::filesystem::remove(plan_file, ec);
    if (ec) detail::fail_input(plan_file + ": cannot remove the earlier plan: " + ec.message());
  }
}
#else
    ;
#endif

// The compiled mode (detail/extern_template.hpp).
HIFES_EXTERN_TEMPLATE(Reproduction reproduce<double>(const TrackSequence<double>&, const PipelineOptions&))

}  // namespace hifes
