// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief A demonstration generator: scripts of pick-carry-place, put-on and put-into actions on
/// rigid objects, played with physically sensible visibility, tracker noise and frame-time jitter.
///
/// It writes a TrackSequence and the ground truth (goals and usages derived from the script's own
/// semantics, never from the inference). Visibility: an object is unseen while the camera looks
/// away (a frame-out interval), while outside the camera's view region, while inside an open box
/// below its rim, while covered by an object resting on it (a stacked dish), and on random
/// tracker drop-outs. Noise: Gaussian per axis. Time: a nominal rate with uniform jitter and
/// dropped frames. Everything random comes from one seed through a portable generator, so a seed
/// gives the same demonstration on every platform.

#include <hifes/detail/extern_template.hpp>
#include <hifes/detail/random.hpp>
#include <hifes/detail/text.hpp>
#include <hifes/errors.hpp>
#include <hifes/track/names.hpp>
#include <hifes/track/sequence.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace hifes::sim {

/// @brief Simple solids; a Box is open at the top and hides what is inside it.
enum class Shape : std::uint8_t { Dish, Box, Toy, Cup };

/// @brief The name of a Shape as reports and JSON print it.
[[nodiscard]] HIFES_INLINE const char* to_string(Shape s) noexcept
#if HIFES_BODIES
{
  switch (s) {
    case Shape::Dish: return "dish";
    case Shape::Box: return "box";
    case Shape::Toy: return "toy";
    case Shape::Cup: return "cup";
  }
  return "?";
}
#else
    ;
#endif

/// @brief A rigid object: a solid of the given radius (half-width for a box) and height (m),
/// whose tracked position is its centre.
struct SimObject {
  std::string name;                                    ///< the object's name
  Shape shape = Shape::Dish;                           ///< its shape (as the renderer draws it)
  double radius = 0.09;                                ///< its radius (m)
  double height = 0.02;                                ///< its height (m)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< its centre at the start (m)
  std::size_t line = 0;  ///< its line in the script file (0: built in code), for located messages
};

/// @brief Move: pick, carry and place at @c to. PutOn: onto @c target. PutInto: into @c target.
/// Cover: turn the object (a container: box or cup) over @c target, standing where @c target
/// stands; from then on @c target is inside it, hidden, and moves with it (a Move slides it
/// along). LiftOff: lift a turned-over container off what it covers, to @c to, leaving that
/// behind where it is.
enum class ActionKind : std::uint8_t { Move, PutOn, PutInto, Cover, LiftOff };

/// @brief One hand action, from @c start for @c duration seconds. Objects resting on or in the
/// moved object ride along.
struct Action {
  ActionKind kind = ActionKind::Move;            ///< what the hand does
  std::string object;                            ///< the object it does it to
  std::string target;                            ///< for PutOn / PutInto
  Eigen::Vector3d to = Eigen::Vector3d::Zero();  ///< for Move: the final centre
  double start = 0.0;                            ///< when it begins (s)
  double duration = 2.0;                         ///< how long it takes (s)
  double clearance = 0.15;                       ///< lift height above the higher end point (m)
  /// For PutOn: how far (m) the object sinks into the one below, as dishes of one kind nest
  /// (0: it rests on the other's top; the other's height minus this is how much higher it rests).
  double sink = 0.0;
};

/// @brief Frames [from, to) (by index in the generated track) in which @c object (all objects
/// when empty) is not detected: a chosen drop-out, for studies.
struct FrameDrop {
  std::size_t from = 0;  ///< the first frame of the drop-out
  std::size_t to = 0;    ///< the frame after its last
  std::string object;    ///< the object missed
};

/// @brief The tracker and camera model.
struct TrackerModel {
  double rate_hz = 15.0;          ///< nominal frame rate
  double time_jitter = 0.2;       ///< each period varies by up to this fraction
  double frame_drop = 0.02;       ///< probability that a frame is skipped
  double position_sigma = 0.002;  ///< Gaussian noise per axis (m)
  double dropout = 0.02;          ///< probability per object per frame of a missed detection
  /// Camera view region (world AABB): objects outside are not seen.
  Eigen::Vector3d view_min = Eigen::Vector3d(-10, -10, -10);
  Eigen::Vector3d view_max = Eigen::Vector3d(
      10, 10, 10);  ///< the upper corner of the camera's view box (m); outside it, objects are out of frame
  /// Intervals [from, to) in seconds where the camera sees nothing (it looks away).
  std::vector<std::pair<double, double>> frame_outs;
  /// Chosen drop-outs by frame index (Visibility::Dropout), besides the random ones.
  std::vector<FrameDrop> drops;
  /// Report each seen object's visible fraction (track-format extension): 1 minus the share of
  /// its top face that objects resting on it cover.
  bool visible_fraction = false;
};

/// @brief A whole demonstration to play.
struct Script {
  std::vector<SimObject> objects;     ///< the objects, in the track's order
  std::vector<Place<double>> places;  ///< the places
  std::vector<Action> actions;        ///< what the person does, in any order (sorted by start time)
  double duration = 10.0;             ///< the length of the demonstration (s)
  TrackerModel tracker;               ///< how the tracker sees it
};

/// @brief Why an object was unseen in a frame.
enum class Visibility : std::uint8_t { Visible, FrameOut, OutOfView, InsideBox, Covered, Dropout };

/// @brief The truth of a generated demonstration.
struct GroundTruth {
  std::vector<std::string> goals;   ///< sorted PDDL facts, as ObserveResult::goal_strings()
  std::vector<std::string> usages;  ///< sorted PDDL facts, as ObserveResult::usage_strings()
  std::vector<std::vector<Eigen::Vector3d>> position;  ///< true centre [object][frame]
  std::vector<std::vector<Visibility>> visibility;     ///< [object][frame]
  /// The object that hides [object][frame] (InsideBox or Covered), or -1.
  std::vector<std::vector<int>> hidden_by;
  /// 1 where [object][frame] is a container turned over (upside down, after a Cover).
  std::vector<std::vector<std::uint8_t>> inverted;
};

/// @brief Writes the goals and usages of @p truth as two comment lines of the track format:
/// "# truth goals: (at cup shelf) ..." and "# truth usages: (as-mat tray) ...".
HIFES_INLINE void write_truth(std::ostream& out, const GroundTruth& truth)
#if HIFES_BODIES
{
  out << "# truth goals:";
  for (const auto& g : truth.goals) out << ' ' << g;
  out << "\n# truth usages:";
  for (const auto& u : truth.usages) out << ' ' << u;
  out << '\n';
}
#else
    ;
#endif

/// @brief A generated demonstration: what the tracker reported and what really happened.
struct Demonstration {
  TrackSequence<double> track;  ///< what the tracker gave
  GroundTruth truth;            ///< what really happened
};

/// @brief What a script may generate: observations are frames (duration x rate) x objects.
/// Generation takes about 1 us and 120 bytes per observation, so the ceiling is about 2.5 s and
/// 250 MiB (a longer demonstration is many scripts, or a tracker's own file).
struct GeneratorLimits {
  /// Most observations a script may generate (for example 10 objects, 58 minutes at 60 Hz).
  static constexpr std::size_t max_observations = std::size_t{1} << 21;
};

namespace detail {

using ::hifes::detail::Rng;

HIFES_INLINE double smoothstep(double x)
#if HIFES_BODIES
{
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
}
#else
    ;
#endif

/// Pick-carry-place path: rise, traverse and descend overlap, so the speed never drops to zero
/// inside the motion; the ends are vertical (into a box, onto a stack).
HIFES_INLINE Eigen::Vector3d path(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double clearance,
                                  double tau)
#if HIFES_BODIES
{
  const double s = smoothstep(tau);
  const double top = std::max(p0.z(), p1.z()) + clearance;
  const double h = smoothstep((s - 0.2) / 0.6);
  Eigen::Vector3d p = p0 + h * (p1 - p0);
  const double up = smoothstep(s / 0.35), down = smoothstep((s - 0.65) / 0.35);
  p.z() = s < 0.5 ? p0.z() + (top - p0.z()) * up : top + (p1.z() - top) * down;
  return p;
}
#else
    ;
#endif

/// A script that cannot be played as written: what is wrong, and in which object, action or
/// frame-out (its index), so a reader can name the line.
struct ScriptFault {
  enum class In : std::uint8_t { Object, Action, FrameOut } in = In::Action;
  std::size_t index = 0;
  std::string what;
};

/// The semantic checks of a script: object names once each; every action on known objects;
/// every action and frame-out ordered and inside the duration; nothing put on, into or under
/// itself, or into a cycle (a put that would make an object rest, at the end of a chain, on itself).
/// With @p within_duration false, actions and frame-outs may run past the duration (code that
/// plays the first seconds of a script); a script file must keep them inside.
HIFES_INLINE std::optional<ScriptFault> script_fault(const Script& script, bool within_duration = true)
#if HIFES_BODIES
{
  using In = ScriptFault::In;
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < script.objects.size(); ++i) {
    if (!index.emplace(canonical_name(script.objects[i].name), i).second)
      return ScriptFault{In::Object, i,
                         "expected each object once, found '" + script.objects[i].name + "' again"};
  }
  const auto fmt = [](double v) { return ::hifes::detail::format_number(v); };
  for (std::size_t i = 0; i < script.tracker.frame_outs.size(); ++i) {
    const auto [from, to] = script.tracker.frame_outs[i];
    if (!(from < to))
      return ScriptFault{
          In::FrameOut, i,
          "expected a frame-out that ends after it starts, found " + fmt(from) + " to " + fmt(to)};
    if (from < 0.0 || (within_duration && to > script.duration))
      return ScriptFault{In::FrameOut, i,
                         "expected a frame-out inside the duration (0 to " + fmt(script.duration) +
                             " s), found " + fmt(from) + " to " + fmt(to)};
  }
  std::vector<std::size_t> order(script.actions.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return script.actions[a].start < script.actions[b].start;
  });
  std::map<std::string, std::string> below;  // what each object rests on or in, in time order
  for (std::size_t i : order) {
    const auto& a = script.actions[i];
    const double end = a.start + a.duration;
    if (within_duration && end > script.duration + 1e-9)
      return ScriptFault{In::Action, i,
                         "expected an action that ends by the script's duration (" + fmt(script.duration) +
                             " s), found one ending at " + fmt(end) + " s"};
    const std::string o = canonical_name(a.object);
    const bool two = a.kind != ActionKind::Move && a.kind != ActionKind::LiftOff;
    for (const auto* n : {&a.object, two ? &a.target : nullptr}) {
      if (n && !index.count(canonical_name(*n)))
        return ScriptFault{In::Action, i, "expected an object of the script, found unknown '" + *n + "'"};
    }
    if (!(a.sink >= 0.0)) return ScriptFault{In::Action, i, "expected a sink >= 0 (m), found " + fmt(a.sink)};
    if (!two) {
      below.erase(o);
      continue;
    }
    const std::string t = canonical_name(a.target);
    const SimObject& lo = script.objects[index.at(o)];
    const SimObject& lt = script.objects[index.at(t)];
    if (a.sink > 0.0 && (a.kind != ActionKind::PutOn || !(a.sink < lt.height)))
      return ScriptFault{In::Action, i,
                         "expected a sink less than the height of '" + a.target + "' (" + fmt(lt.height) +
                             " m), found " + fmt(a.sink)};
    if (a.kind == ActionKind::Cover && lo.shape != Shape::Box && lo.shape != Shape::Cup)
      return ScriptFault{In::Action, i, "expected a box or a cup to turn over, found '" + a.object + "'"};
    if (a.kind == ActionKind::Cover && o != t && !(lt.radius < lo.radius && lt.height < lo.height))
      return ScriptFault{
          In::Action, i,
          "expected '" + a.target + "' to fit under '" + a.object + "' (smaller radius and height)"};
    const char* verb = a.kind == ActionKind::PutOn ? "on" : a.kind == ActionKind::PutInto ? "into" : "under";
    if (o == t)
      return ScriptFault{In::Action, i,
                         "expected two objects, found '" + a.object + "' put " + verb + " itself"};
    // Cover turns the container (object) over the target: the target is then in the container.
    const std::string& lower = a.kind == ActionKind::Cover ? o : t;
    const std::string& upper = a.kind == ActionKind::Cover ? t : o;
    std::size_t steps = 0;
    for (auto it = below.find(lower); it != below.end() && steps <= below.size();
         it = below.find(it->second), ++steps) {
      if (it->second == upper)
        return ScriptFault{In::Action, i,
                           "expected no cycle, found '" + upper + "' put " + verb + " '" + lower +
                               "', which already rests on or in it"};
    }
    if (lower == upper) continue;
    below[upper] = lower;
  }
  return std::nullopt;
}
#else
    ;
#endif

}  // namespace detail

/// @brief The range of the script setting @p setting ("duration", "rate", "jitter", "frame-drop",
/// "noise", "dropout"): nullopt when @p v is in it (or the setting has none), else the message.
HIFES_INLINE std::optional<std::string> setting_fault(const std::string& setting, double v)
#if HIFES_BODIES
{
  const auto in = [&](bool ok, const char* range) -> std::optional<std::string> {
    if (ok) return std::nullopt;
    return "expected " + setting + " in " + range + ", found " + ::hifes::detail::format_number(v);
  };
  if (setting == "duration") return in(v > 0.0 && v <= 1e5, "(0, 1e5] s");
  if (setting == "rate") return in(v > 0.0 && v <= 1000.0, "(0, 1000] Hz");
  if (setting == "jitter" || setting == "frame-drop") return in(v >= 0.0 && v < 1.0, "[0, 1)");
  if (setting == "noise") return in(v >= 0.0 && v < 1.0, "[0, 1) m");
  if (setting == "dropout") return in(v >= 0.0 && v <= 1.0, "[0, 1]");
  return std::nullopt;
}
#else
    ;
#endif

/// @brief The observations @p script would generate beyond GeneratorLimits: nullopt within them, else
/// the message (duration, rate and object count are in it).
HIFES_INLINE std::optional<std::string> size_fault(const Script& script)
#if HIFES_BODIES
{
  const double frames = std::floor(script.duration * script.tracker.rate_hz) + 1.0;
  const double n = frames * static_cast<double>(script.objects.size());
  if (n <= static_cast<double>(GeneratorLimits::max_observations)) return std::nullopt;
  const auto fmt = [](double v) { return ::hifes::detail::format_number(v); };
  return "expected at most " + std::to_string(GeneratorLimits::max_observations) +
         " observations (duration x rate x objects) from a script, found " + fmt(script.duration) + " s x " +
         fmt(script.tracker.rate_hz) + " Hz x " + std::to_string(script.objects.size()) +
         " objects = " + fmt(n);
}
#else
    ;
#endif

namespace detail {
/// The checks of generate() that need no object index, in the order generate() reports them.
HIFES_INLINE void check_playable(const Script& script)
#if HIFES_BODIES
{
  const auto& tm = script.tracker;
  HIFES_REQUIRE(!script.objects.empty(), "a script needs at least one object");
  const std::pair<const char*, double> settings[] = {
      {"duration", script.duration}, {"rate", tm.rate_hz},         {"jitter", tm.time_jitter},
      {"frame-drop", tm.frame_drop}, {"noise", tm.position_sigma}, {"dropout", tm.dropout}};
  for (const auto& [setting, value] : settings) {
    if (const auto fault = setting_fault(setting, value))
      ::hifes::detail::fail_precondition("generate", *fault);
  }
  for (const auto& o : script.objects) {
    HIFES_REQUIRE(o.radius > 0.0 && o.height > 0.0 && o.position.allFinite(),
                  "object '" + o.name + "' has a bad size or position");
  }
  if (const auto fault = detail::script_fault(script, false))
    ::hifes::detail::fail_precondition("generate", fault->what);
  if (const auto fault = size_fault(script)) ::hifes::detail::fail_limit("script", 0, 0, *fault);
}
#else
    ;
#endif

/// The physical scene of a demonstration being played: where each object is, what it rests on
/// or in, how far it sank into that, and which containers are turned over. generate() moves it
/// frame by frame.
struct Stage {
  const Script& script;
  std::vector<std::string> names;            // canonical, in the script's order
  std::map<std::string, std::size_t> index;  // name -> object
  std::vector<Eigen::Vector3d> pos;          // each object's true centre
  std::vector<int> parent;                   // what each object rests on / in, or -1
  std::vector<double> sink;                  // how far each object sank into the one below
  std::vector<ActionKind> parent_kind;       // how it came to rest there
  std::vector<std::uint8_t> inverted;        // a container turned over something

  explicit Stage(const Script& s) : script(s) {
    for (const auto& o : script.objects) {
      names.push_back(canonical_name(o.name));
      index[names.back()] = names.size() - 1;
    }
    const std::size_t no = names.size();
    for (const auto& o : script.objects) pos.push_back(o.position);
    parent.assign(no, -1);
    sink.assign(no, 0.0);
    parent_kind.assign(no, ActionKind::Move);
    inverted.assign(no, 0);
  }
  [[nodiscard]] std::size_t size() const { return names.size(); }
  [[nodiscard]] std::size_t find(const std::string& n) const {
    const auto it = index.find(to_lower_name(n));
    if (it == index.end())
      ::hifes::detail::fail_precondition("generate", "unknown object '" + n + "' in an action");
    return it->second;
  }
  // A relation must never close a cycle (the riders of a move are found by walking it).
  void link(std::vector<int>& par, std::size_t child, std::size_t carrier) const {
    std::size_t steps = 0;
    for (int c = static_cast<int>(carrier); c >= 0; c = par[static_cast<std::size_t>(c)]) {
      if (static_cast<std::size_t>(c) == child || ++steps > size())
        ::hifes::detail::fail_precondition(
            "generate", "'" + names[child] + "' would rest on or in '" + names[carrier] +
                            "', which rests on or in it (check the objects' sizes and positions)");
    }
    par[child] = static_cast<int>(carrier);
  }
  // What rests on or in what at the start (an object may start inside a box, or on a dish).
  void initial_relations() {
    const std::size_t no = size();
    for (std::size_t k = 0; k < no; ++k) {
      const auto& o = script.objects[k];
      for (std::size_t j = 0; j < no && parent[k] < 0; ++j) {
        if (j == k) continue;
        const auto& c = script.objects[j];
        const double horiz = (pos[k] - pos[j]).head<2>().norm();
        const double bottom = pos[k].z() - 0.5 * o.height, c_top = pos[j].z() + 0.5 * c.height,
                     c_bottom = pos[j].z() - 0.5 * c.height;
        if (c.shape == Shape::Box && horiz + o.radius <= c.radius + 0.01 && bottom >= c_bottom - 0.01 &&
            bottom < c_top) {
          parent[k] = static_cast<int>(j), parent_kind[k] = ActionKind::PutInto;
        } else if (std::abs(bottom - c_top) <= 0.01 && horiz <= c.radius) {
          parent[k] = static_cast<int>(j), parent_kind[k] = ActionKind::PutOn;
        }
      }
    }
    for (std::size_t k = 0; k < no; ++k) {
      if (parent[k] < 0) continue;
      const auto j = static_cast<std::size_t>(parent[k]);
      parent[k] = -1;
      link(parent, k, j);
    }
  }
  // Everything resting on or in @p root, directly or not.
  [[nodiscard]] std::vector<std::size_t> subtree(std::size_t root) const {
    std::vector<std::size_t> out;
    std::vector<std::size_t> stack{root};
    while (!stack.empty()) {
      const std::size_t c = stack.back();
      stack.pop_back();
      for (std::size_t k = 0; k < size(); ++k) {
        if (parent[k] == static_cast<int>(c)) out.push_back(k), stack.push_back(k);
      }
    }
    return out;
  }
  // Where action @p a takes object @p k.
  [[nodiscard]] Eigen::Vector3d target_of(const Action& a, std::size_t k) const {
    const auto& o = script.objects[k];
    if (a.kind == ActionKind::Move || a.kind == ActionKind::LiftOff) return a.to;
    const std::size_t t = find(a.target);
    const auto& to = script.objects[t];
    if (a.kind == ActionKind::PutOn)
      return pos[t] + Eigen::Vector3d(0, 0, 0.5 * (to.height + o.height) - a.sink);
    if (a.kind == ActionKind::Cover)
      return Eigen::Vector3d(pos[t].x(), pos[t].y(), pos[t].z() - 0.5 * to.height + 0.5 * o.height);
    return Eigen::Vector3d(pos[t].x(), pos[t].y(), pos[t].z() - 0.5 * to.height + 0.5 * o.height + 0.005);
  }
  // How the camera could see object @p k, before the tracker's misses: out of frame, out of
  // view, inside or under a container, covered by what rests on it (and by what), or visible.
  [[nodiscard]] std::pair<Visibility, int> placement(std::size_t k, bool frame_out) const {
    const auto& tm = script.tracker;
    const auto& o = script.objects[k];
    if (frame_out) return {Visibility::FrameOut, -1};
    if ((pos[k].array() < tm.view_min.array()).any() || (pos[k].array() > tm.view_max.array()).any())
      return {Visibility::OutOfView, -1};
    for (std::size_t j = 0; j < size(); ++j) {
      if (j == k) continue;
      const auto& c = script.objects[j];
      const double horiz = (pos[k] - pos[j]).head<2>().norm();
      const double top = pos[k].z() + 0.5 * o.height, bottom = pos[k].z() - 0.5 * o.height;
      const double c_top = pos[j].z() + 0.5 * c.height, c_bottom = pos[j].z() - 0.5 * c.height;
      const int by = static_cast<int>(j);
      if (inverted[j] && horiz + o.radius <= c.radius + 0.01 && c_bottom <= top - 0.01 && top <= c_top) {
        return {Visibility::InsideBox, by};  // under a turned-over container: its rim is below k's top
      } else if (c.shape == Shape::Box && !inverted[j] && horiz + o.radius <= c.radius + 0.01 &&
                 top <= c_top && bottom >= c_bottom - 0.01) {
        return {Visibility::InsideBox, by};
      } else if (c_bottom - top >= -0.01 - sink[j] && c_bottom - top <= 0.03 &&
                 horiz + o.radius <= c.radius + 0.01) {
        return {Visibility::Covered, by};
      }
    }
    return {Visibility::Visible, -1};
  }
  // The share of k's top face that objects resting on it leave visible (centred discs), to 0.01.
  [[nodiscard]] double visible_fraction(std::size_t k) const {
    const auto& o = script.objects[k];
    double covered = 0.0;
    for (std::size_t j = 0; j < size(); ++j) {
      if (j == k) continue;
      const auto& c = script.objects[j];
      const double gap = (pos[j].z() - 0.5 * c.height) - (pos[k].z() + 0.5 * o.height);
      if (gap >= -0.01 && gap <= 0.03 && (pos[k] - pos[j]).head<2>().norm() < o.radius) {
        covered += std::min(1.0, (c.radius * c.radius) / (o.radius * o.radius));
      }
    }
    return std::round(100.0 * std::clamp(1.0 - covered, 0.0, 1.0)) / 100.0;
  }
};

/// The goals of the script's end state (@p stage after the last frame) in @p truth.
HIFES_INLINE void truth_goals(const Stage& stage, GroundTruth& truth)
#if HIFES_BODIES
{
  const auto& names = stage.names;
  for (std::size_t k = 0; k < stage.size(); ++k) {
    if (stage.parent[k] >= 0) {
      const char* rel = stage.parent_kind[k] == ActionKind::PutOn ? "(on " : "(in ";  // PutInto, Cover: in
      truth.goals.push_back(rel + names[k] + " " + names[static_cast<std::size_t>(stage.parent[k])] + ")");
    } else {
      for (const auto& p : stage.script.places) {
        if (p.contains(stage.pos[k])) {
          truth.goals.push_back("(at " + names[k] + " " + p.name + ")");
          break;
        }
      }
    }
  }
}
#else
    ;
#endif

/// The usages in @p truth, from replaying the attachments of the actions (in @p order) from the
/// relations at the start (@p par, @p kind): put-on -> as-mat, put-into -> as-storage, a move of
/// a carrier with something resting on / in it -> as-tray / as-container.
HIFES_INLINE void truth_usages(const Stage& stage, const std::vector<std::size_t>& order,
                               std::vector<int> par, std::vector<ActionKind> kind, GroundTruth& truth)
#if HIFES_BODIES
{
  const auto& script = stage.script;
  const auto& names = stage.names;
  const std::size_t no = stage.size();
  // An object inside a box from the start and taken out of it showed the box's as-storage.
  for (std::size_t k = 0; k < no; ++k) {
    if (par[k] < 0 || kind[k] != ActionKind::PutInto) continue;
    for (const auto& a : script.actions) {
      if (stage.find(a.object) == k) {
        truth.usages.push_back("(as-storage " + names[static_cast<std::size_t>(par[k])] + ")");
        break;
      }
    }
  }
  std::vector<std::uint8_t> inv(no, 0);
  for (std::size_t i : order) {
    const Action& a = script.actions[i];
    const std::size_t k = stage.find(a.object);
    if (a.kind == ActionKind::LiftOff && inv[k]) {
      for (std::size_t r = 0; r < no; ++r) {
        if (par[r] == static_cast<int>(k) && kind[r] == ActionKind::Cover) par[r] = -1;  // left behind
      }
    }
    // Every carrier that this action moves (k and all that rests on or in it) carries its riders.
    std::vector<std::size_t> moved{k};
    for (std::size_t i2 = 0; i2 < moved.size(); ++i2) {
      for (std::size_t r = 0; r < no; ++r) {
        if (par[r] == static_cast<int>(moved[i2])) {
          truth.usages.push_back(std::string(kind[r] == ActionKind::PutOn ? "(as-tray " : "(as-container ") +
                                 names[moved[i2]] + ")");
          moved.push_back(r);
        }
      }
    }
    par[k] = -1;
    if (!(inv[k] && a.kind != ActionKind::Cover) && a.kind != ActionKind::LiftOff) {
      inv[k] = 0;
      for (std::size_t r = 0; r < no; ++r) {
        if (par[r] == static_cast<int>(k) && kind[r] == ActionKind::Cover) par[r] = -1;
      }
    }
    if (a.kind == ActionKind::Cover) {
      const std::size_t tgt = stage.find(a.target);
      stage.link(par, tgt, k);
      kind[tgt] = ActionKind::Cover;
      inv[k] = 1;
      truth.usages.push_back("(as-storage " + names[k] + ")");  // the container held it
    } else if (a.kind != ActionKind::Move && a.kind != ActionKind::LiftOff) {
      const std::size_t tgt = stage.find(a.target);
      stage.link(par, k, tgt);
      kind[k] = a.kind;
      truth.usages.push_back(std::string(a.kind == ActionKind::PutOn ? "(as-mat " : "(as-storage ") +
                             names[tgt] + ")");
    }
  }
}
#else
    ;
#endif
}  // namespace detail

/// @brief Plays @p script with the randomness of @p seed.
/// A duration shorter than the actions plays the script's first seconds.
/// @throws InvalidArgument on an unknown object, a bad shape size, a non-positive duration or rate,
///         a setting out of its range (setting_fault), a fault of detail::script_fault
///         (an object put on itself, a cycle, a reversed frame-out, a cover that does not fit);
///         LimitError beyond GeneratorLimits (size_fault).
[[nodiscard]] HIFES_INLINE Demonstration generate(const Script& script, std::uint64_t seed)
#if HIFES_BODIES
{
  // Over 80 lines: one loop over the frames with the state it moves (the Stage, the actions under
  // way, the tracker's bursts and its random numbers, drawn in one order).
  detail::check_playable(script);
  const auto& tm = script.tracker;
  detail::Stage stage(script);
  const std::size_t no = stage.size();
  struct Active {
    std::size_t action;
    std::size_t object;
    Eigen::Vector3d p0, p1;
    std::vector<std::pair<std::size_t, Eigen::Vector3d>> riders;  // object, offset to the mover
  };
  std::vector<std::size_t> order(script.actions.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return script.actions[a].start < script.actions[b].start;
  });
  for (const auto& d : tm.drops) {
    HIFES_REQUIRE(d.from <= d.to, "a chosen drop-out of frames " + std::to_string(d.from) + " to " +
                                      std::to_string(d.to) + " ends before it starts");
    if (!d.object.empty()) (void)stage.find(d.object);
  }
  for (const auto& a : script.actions) {
    HIFES_REQUIRE(std::isfinite(a.start) && a.start >= 0.0 && std::isfinite(a.duration) && a.duration > 0.0,
                  "action on '" + a.object + "' has a bad start or duration");
    HIFES_REQUIRE((a.kind != ActionKind::Move && a.kind != ActionKind::LiftOff) || a.to.allFinite(),
                  "move of '" + a.object + "' has a bad target");
  }
  const double period = 1.0 / tm.rate_hz;

  detail::Rng rng(seed);
  Demonstration demo{TrackSequence<double>(stage.names), {}};
  for (const auto& p : script.places) demo.track.add_place(p.name, p.min, p.max);
  auto& truth = demo.truth;
  truth.position.assign(no, {});
  truth.visibility.assign(no, {});
  truth.hidden_by.assign(no, {});
  truth.inverted.assign(no, {});

  stage.initial_relations();
  auto& pos = stage.pos;
  auto& parent = stage.parent;
  auto& parent_kind = stage.parent_kind;
  auto& inverted = stage.inverted;
  const std::vector<int> initial_parent = parent;
  const std::vector<ActionKind> initial_kind = parent_kind;
  std::vector<Active> active;
  std::size_t next = 0;
  std::vector<int> dropout_left(no, 0);

  double t = 0.0;
  std::vector<Observation<double>> obs(no);
  while (t <= script.duration) {
    // Start actions due, finish actions done.
    while (next < order.size() && script.actions[order[next]].start <= t) {
      const Action& a = script.actions[order[next]];
      const std::size_t k = stage.find(a.object);
      Active act{order[next], k, pos[k], stage.target_of(a, k), {}};
      parent[k] = -1;
      stage.sink[k] = a.kind == ActionKind::PutOn ? a.sink : 0.0;
      if (inverted[k] && a.kind == ActionKind::LiftOff) {
        // lifted off what it covers: that stays where it is
        for (std::size_t r = 0; r < no; ++r) {
          if (parent[r] == static_cast<int>(k) && parent_kind[r] == ActionKind::Cover) parent[r] = -1;
        }
      } else if (inverted[k] && a.kind != ActionKind::Cover) {
        // a turned-over container slides: what is under it stays under it and comes along
      } else {
        for (std::size_t r = 0; r < no; ++r) {
          if (parent[r] == static_cast<int>(k) && parent_kind[r] == ActionKind::Cover) parent[r] = -1;
        }
        inverted[k] = a.kind == ActionKind::Cover ? 1 : 0;  // turned over as it is picked up
      }
      for (std::size_t r : stage.subtree(k)) act.riders.emplace_back(r, pos[r] - pos[k]);
      active.push_back(act);
      ++next;
    }
    for (auto it = active.begin(); it != active.end();) {
      const Action& a = script.actions[it->action];
      const double tau = (t - a.start) / a.duration;
      pos[it->object] = detail::path(it->p0, it->p1, a.clearance, std::min(tau, 1.0));
      for (const auto& [r, off] : it->riders) pos[r] = pos[it->object] + off;
      if (tau >= 1.0) {
        if (a.kind == ActionKind::Cover) {
          const std::size_t tgt = stage.find(a.target);
          stage.link(parent, tgt, it->object);
          parent_kind[tgt] = ActionKind::Cover;
          inverted[it->object] = 1;
        } else if (a.kind != ActionKind::Move && a.kind != ActionKind::LiftOff) {
          stage.link(parent, it->object, stage.find(a.target));
          parent_kind[it->object] = a.kind;
        }
        it = active.erase(it);
      } else {
        ++it;
      }
    }
    // Visibility, then the tracker's misses and noise.
    bool frame_out = false;
    for (const auto& [a, b] : tm.frame_outs) frame_out |= t >= a && t < b;
    for (std::size_t k = 0; k < no; ++k) {
      auto [v, by] = stage.placement(k, frame_out);
      for (const auto& d : tm.drops) {
        const std::size_t frame = demo.track.frame_count();
        if (v == Visibility::Visible && frame >= d.from && frame < d.to &&
            (d.object.empty() || stage.find(d.object) == k))
          v = Visibility::Dropout;
      }
      if (v == Visibility::Visible && dropout_left[k] > 0) v = Visibility::Dropout;
      if (v == Visibility::Visible && rng.uniform() < tm.dropout) {
        v = Visibility::Dropout;
        dropout_left[k] = static_cast<int>(rng.uniform() * 3.0);  // bursts of 1-3 frames
      } else if (dropout_left[k] > 0) {
        --dropout_left[k];
      }
      truth.position[k].push_back(pos[k]);
      truth.visibility[k].push_back(v);
      truth.hidden_by[k].push_back(by);
      truth.inverted[k].push_back(inverted[k]);
      if (v == Visibility::Visible) {
        const Eigen::Vector3d noise(rng.normal(), rng.normal(), rng.normal());
        // A tracker prints a tenth of a millimetre; so do we, so files stay readable.
        const Eigen::Vector3d p = (1e4 * (pos[k] + tm.position_sigma * noise)).array().round() / 1e4;
        obs[k] = Observation<double>::seen(p);
        if (tm.visible_fraction) obs[k].visible_fraction = stage.visible_fraction(k);
      } else {
        obs[k] = Observation<double>::unseen();
      }
    }
    demo.track.append_frame(std::round(t * 1e4) / 1e4, obs);  // times to 0.1 ms
    double dt = period * (1.0 + tm.time_jitter * (2.0 * rng.uniform() - 1.0));
    while (rng.uniform() < tm.frame_drop) dt += period;
    t += dt;
  }
  // Ground truth from the script's semantics.
  detail::truth_goals(stage, truth);
  detail::truth_usages(stage, order, initial_parent, initial_kind, truth);
  std::sort(truth.goals.begin(), truth.goals.end());
  std::sort(truth.usages.begin(), truth.usages.end());
  truth.usages.erase(std::unique(truth.usages.begin(), truth.usages.end()), truth.usages.end());
  return demo;
}
#else
    ;
#endif

}  // namespace hifes::sim
