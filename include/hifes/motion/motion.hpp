// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Motion a robot can execute for a plan: one arm per held object from grasp to release,
/// a base pose (floor position, yaw, lifter height) per step from which every waypoint of the step
/// is reachable, the waypoints of each kind of step, and Aero's IK joints for each (docs/motion.md).
///
/// The scene comes from the inference (motion_scene()): where each object starts and ends, how
/// tall it is, and the height of each place's surface, all estimated from the track. The base
/// stands on the floor (MotionOptions::floor_z), never over a place's footprint; its lifter sets
/// the height of body_link within the limits of aero.urdf.

#include <hifes/detail/extern_template.hpp>
#include <hifes/infer/observe.hpp>
#include <hifes/motion/aero.hpp>
#include <hifes/motion/ik.hpp>
#include <hifes/plan/planner.hpp>
#include <hifes/plan/tidy_problem.hpp>
#include <hifes/report/write.hpp>
#include <hifes/track/sequence.hpp>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace hifes {

/// @brief Aero's mobile base and lifter (typeFCESy: typeC lifter, typeE wheels), from aero.urdf.
///
/// The lifter is the planar leg ankle_joint -> (0.25 m) -> knee_joint -> (0.25 m), whose mimic
/// joints keep the waist level. hifes drives it with ankle_joint = -knee_joint = θ ∈ [0, 1.5707]
/// (the URDF limits), which keeps body_link straight above base_link at 0.5655 + 0.5 cos θ m.
struct AeroBase {
  /// Fixed heights from base_link to body_link, stretched lifter (θ = 0): base_link ->
  /// wheel_base_link 0.075, -> wheels_top_link 0.115, -> lifter_base_link 0.005, -> ankle 0.05,
  /// shank 0.25, knee link 0.12, thigh 0.25, -> lifter_top_link 0.055, waist 0.010 + 0.1355.
  static constexpr double body_stretched =
      0.075 + 0.115 + 0.005 + 0.05 + 0.25 + 0.12 + 0.25 + 0.055 + 0.010 + 0.1355;
  static constexpr double leg = 0.25;           ///< shank and thigh length (m)
  static constexpr double lifter_max = 1.5707;  ///< ankle_joint upper limit = -knee_joint lower limit (rad)
  /// The wheel base's collision box (wheel_base_link: box 0.72 x 0.52 m centred 0.018 m ahead of
  /// base_link): its extent ahead of, behind and beside base_link on the floor.
  static constexpr double foot_front = 0.018 + 0.36;  ///< the extent ahead of base_link (m)
  static constexpr double foot_back = 0.36 - 0.018;   ///< behind it (m)
  static constexpr double foot_half_width = 0.26;     ///< to either side (m)
  /// Top of that box above the floor: 0.075 + 0.0375 + 0.149 / 2.
  static constexpr double base_top = 0.075 + 0.0375 + 0.0745;
  /// The upper body (torso, shoulders, lifter) fits in a vertical cylinder of this radius around
  /// body_link: the shoulder joints are 0.194 m from its axis.
  static constexpr double torso_radius = 0.22;

  /// @brief Highest body_link above the floor (lifter stretched), m.
  [[nodiscard]] static double body_max() { return body_stretched; }
  /// @brief Lowest body_link above the floor (lifter folded to its URDF limit), m.
  [[nodiscard]] static double body_min() { return body_stretched - 2.0 * leg * (1.0 - std::cos(lifter_max)); }
  /// @brief The lifter angle θ (ankle_joint = θ, knee_joint = -θ) that sets body_link @p height m
  /// above the floor. @throws InvalidArgument outside [body_min(), body_max()].
  [[nodiscard]] static double lifter_angle(double height) {
    HIFES_REQUIRE(height >= body_min() - 1e-12 && height <= body_max() + 1e-12,
                  "body_link height " + detail::format_number(height) + " m is outside the lifter's range");
    return std::acos(std::clamp(1.0 - (body_stretched - height) / (2.0 * leg), -1.0, 1.0));
  }
};

/// @brief Where the robot stands for a step: base_link on the floor at (x, y) facing yaw (rad,
/// about the world's vertical; 0 faces +x), and body_link @c height m above the floor.
struct BasePose {
  double x = 0.0;                            ///< position of base_link on the floor (m)
  double y = 0.0;                            ///< position of base_link on the floor (m)
  double yaw = 0.0;                          ///< heading about the vertical (rad)
  double height = AeroBase::body_stretched;  ///< the lifter's body height (m)
  /// @brief The lifter's ankle_joint angle (knee_joint is its negative), rad.
  [[nodiscard]] double lifter() const { return AeroBase::lifter_angle(height); }
  /// @brief world_T_body_link with the floor at world z = @p floor_z.
  [[nodiscard]] Eigen::Isometry3d body(double floor_z = 0.0) const {
    Eigen::Isometry3d T(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    T.translation() = Eigen::Vector3d(x, y, floor_z + height);
    return T;
  }
  /// @brief Equal when every field is equal.
  friend bool operator==(const BasePose& a, const BasePose& b) {
    return a.x == b.x && a.y == b.y && a.yaw == b.yaw && a.height == b.height;
  }
  /// @brief Not operator==.
  friend bool operator!=(const BasePose& a, const BasePose& b) { return !(a == b); }
};

/// @brief An object of the scene: its centre at the start and at the end of the demonstration
/// (the inference's estimates) and its half height (m), estimated by motion_scene().
struct SceneObject {
  std::string name;                                 ///< the object's name, as in the plan
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  ///< its centre at the first frame (m)
  Eigen::Vector3d end = Eigen::Vector3d::Zero();    ///< its centre at the last frame (m)
  double half_height = 0.03;                        ///< half its height (m)
  bool end_on_surface = true;  ///< at the end it rests on its place's surface (not on or in an object)
  bool start_seen = true;      ///< recognised at the first frame (else estimated)
  bool end_seen = true;        ///< recognised at the last frame (else estimated)
};

/// @brief A place of the scene: its region and the height of its surface (world z, m).
struct ScenePlace {
  Place<double> region;  ///< the place's region, as in the track
  double surface = 0.0;  ///< the height of its surface (m)
};

/// @brief What the motion planner knows of the world.
struct MotionScene {
  std::vector<SceneObject> objects;  ///< every object, in the track's order
  std::vector<ScenePlace> places;    ///< every place
  /// @brief The object named @p n, or null.
  [[nodiscard]] const SceneObject* object(const std::string& n) const {
    for (const auto& o : objects)
      if (o.name == n) return &o;
    return nullptr;
  }
  /// @brief The place named @p n, or null.
  [[nodiscard]] const ScenePlace* place(const std::string& n) const {
    for (const auto& p : places)
      if (p.region.name == n) return &p;
    return nullptr;
  }
};

/// @brief Options of plan_motion().
struct MotionOptions {
  double floor_z = 0.0;         ///< world z of the floor the base stands on (m)
  double clearance = 0.02;      ///< least gap between the base's footprint and any place's footprint (m)
  double grasp_depth = 0.02;    ///< grasp point below the object's top, never below its centre (m)
  double approach = 0.06;       ///< pre-grasp and pre-place above the grasp point (m)
  double lift = 0.08;           ///< lift and retreat above the grasp point (m)
  double rim_clearance = 0.02;  ///< an object's bottom above a container's rim going in or out (m)
  double inside_floor = 0.005;  ///< put into: the object's bottom above the container's (m)
  int max_bases = 32;           ///< most base poses tried with IK per step (the search's bound)
  /// The wheel base (0.19 m tall) may stand under a place whose region starts above it (a table
  /// or a shelf board open below); false keeps it outside every place's footprint.
  bool base_under_places = true;
  IkOptions ik = search_ik();  ///< IK settings of every solve
  /// The IK settings used by default: 300 iterations over all restarts per solve.
  [[nodiscard]] static IkOptions search_ik() {
    IkOptions o;
    o.max_iterations = 300;
    return o;
  }
};

/// @brief pick: pre-grasp, grasp, lift. place (at a place, on an object, into an object):
/// pre-place, place, release (and retreat).
enum class StepKind : std::uint8_t { Pick, Place };

/// @brief Whether a step is reachable, and if not, why.
enum class ReachStatus : std::uint8_t {
  Ok,          ///< every waypoint solved from the chosen base pose
  TooHigh,     ///< above what the arm reaches with the lifter stretched
  TooLow,      ///< below what the arm reaches with the lifter folded
  TooDeep,     ///< too far inside the place region from every edge the base can stand at
  Surface,     ///< the object or the hand would go through the place's surface
  NoSolution,  ///< within the envelope, but no base pose tried lets IK reach all waypoints
};

/// @brief The name of a ReachStatus as reports and JSON print it.
[[nodiscard]] constexpr const char* to_string(ReachStatus s) noexcept {
  switch (s) {
    case ReachStatus::Ok: return "ok";
    case ReachStatus::TooHigh: return "too-high";
    case ReachStatus::TooLow: return "too-low";
    case ReachStatus::TooDeep: return "too-deep";
    case ReachStatus::Surface: return "surface";
    case ReachStatus::NoSolution: return "no-solution";
  }
  return "?";
}

/// @brief The name of an Arm as reports and JSON print it.
[[nodiscard]] inline const char* to_string(Arm a) noexcept { return a == Arm::Right ? "right" : "left"; }
/// @brief The name of a StepKind as reports and JSON print it.
[[nodiscard]] inline const char* to_string(StepKind k) noexcept {
  return k == StepKind::Pick ? "pick" : "place";
}

/// @brief One pose of a step and its IK answer.
struct Waypoint {
  std::string name;  ///< pre-grasp, grasp, lift; pre-place, place, release
  Eigen::Isometry3d world = Eigen::Isometry3d::Identity();  ///< target of the grasp frame, world
  Eigen::Isometry3d body = Eigen::Isometry3d::Identity();   ///< the same in body_link
  IkResult<double> ik;                                      ///< joints (chain order) when ik.ok()
};

/// @brief The motion of one object-handling plan step.
struct StepMotion {
  std::size_t step = 0;             ///< index into the plan
  std::string action;               ///< the ground action, "(hold aero dish-green arm table)"
  std::string object;               ///< the object handled
  std::string place;                ///< the place it is picked from or put at
  StepKind kind = StepKind::Pick;   ///< pick or place
  Arm arm = Arm::Right;             ///< the arm that does it
  BasePose base;                    ///< where the base stands for it
  bool base_moved = true;           ///< the base differs from the previous step's (always for the first)
  std::vector<Waypoint> waypoints;  ///< the arm's poses and joints, approach to retreat
  ReachStatus status = ReachStatus::NoSolution;  ///< Ok, or why the arm cannot do it
  std::string reason;                            ///< for people; empty when Ok
  int ik_calls = 0;  ///< IK solves of this step's base search (not the arm choice's trial of its release)
  /// @brief True when every waypoint was reached.
  [[nodiscard]] bool reachable() const { return status == ReachStatus::Ok; }
};

/// @brief The motion of a whole plan.
struct MotionPlan {
  std::vector<StepMotion> steps;  ///< the object-handling steps, in plan order
  /// @brief The number of steps the arm cannot do.
  [[nodiscard]] std::size_t unreachable() const {
    return static_cast<std::size_t>(
        std::count_if(steps.begin(), steps.end(), [](const StepMotion& s) { return !s.reachable(); }));
  }
  /// @brief True when every step can be done.
  [[nodiscard]] bool ok() const { return unreachable() == 0; }
  /// @brief The motion of plan step @p i, or nullptr (a move, or out of range).
  [[nodiscard]] const StepMotion* at_step(std::size_t i) const {
    for (const auto& s : steps)
      if (s.step == i) return &s;
    return nullptr;
  }
};

namespace detail {

/// Least squares over the scene's rest equations (docs/motion.md, "Sizes and surfaces").
HIFES_INLINE void estimate_sizes(MotionScene& scene,
                                 const std::vector<std::pair<std::string, std::string>>& on_start,
                                 const std::vector<std::pair<std::string, std::string>>& on_end,
                                 const std::vector<std::pair<std::string, std::string>>& in_start,
                                 const std::vector<std::pair<std::string, std::string>>& in_end)
#if HIFES_BODIES
{
  const Eigen::Index no = static_cast<Eigen::Index>(scene.objects.size()),
                     np = static_cast<Eigen::Index>(scene.places.size());
  std::map<std::string, Eigen::Index> index;
  for (Eigen::Index k = 0; k < no; ++k) index.emplace(scene.objects[static_cast<std::size_t>(k)].name, k);
  const auto obj = [&](const std::string& n) -> Eigen::Index {
    const auto it = index.find(n);
    return it == index.end() ? -1 : it->second;
  };
  // The normal equations (A^T W^2 A) x = A^T W^2 b, sparse: each row has one or two unknowns.
  std::vector<Eigen::Triplet<double>> normal;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(no + np);
  const auto eq = [&](std::initializer_list<std::pair<Eigen::Index, double>> row, double b, double w) {
    for (const auto& [i, vi] : row) {
      rhs[i] += w * w * vi * b;
      for (const auto& [j, vj] : row) normal.emplace_back(i, j, w * w * vi * vj);
    }
  };
  constexpr double seen = 10.0, estimated = 2.0, surface_prior = 1.0, size_prior = 1.0;
  const auto rests = [&](bool at_end, const std::vector<std::pair<std::string, std::string>>& on,
                         const std::vector<std::pair<std::string, std::string>>& in) {
    std::vector<bool> supported(static_cast<std::size_t>(no), false);
    const auto w = [&](Eigen::Index k) {
      const auto& o = scene.objects[static_cast<std::size_t>(k)];
      return at_end ? o.end_seen : o.start_seen;
    };
    // on: a's bottom on b's top, z_a - z_b = c_a + c_b; in: bottoms level (a thin floor ignored),
    // z_b - z_a = c_b - c_a. Both: sign * (z_a - z_b) = sign * c_a + c_b.
    for (const auto& [pairs, sign] : {std::make_pair(&on, 1.0), std::make_pair(&in, -1.0)}) {
      for (const auto& [a, b] : *pairs) {
        const auto i = obj(a), j = obj(b);
        if (i < 0 || j < 0) continue;
        supported[static_cast<std::size_t>(i)] = true;
        const auto& pa = at_end ? scene.objects[static_cast<std::size_t>(i)].end
                                : scene.objects[static_cast<std::size_t>(i)].start;
        const auto& pb = at_end ? scene.objects[static_cast<std::size_t>(j)].end
                                : scene.objects[static_cast<std::size_t>(j)].start;
        eq({{i, sign}, {j, 1.0}}, sign * (pa.z() - pb.z()), w(i) && w(j) ? seen : estimated);
      }
    }
    for (Eigen::Index k = 0; k < no; ++k) {
      if (supported[static_cast<std::size_t>(k)]) continue;
      const auto& p = at_end ? scene.objects[static_cast<std::size_t>(k)].end
                             : scene.objects[static_cast<std::size_t>(k)].start;
      for (Eigen::Index q = 0; q < np; ++q) {
        if (scene.places[static_cast<std::size_t>(q)].region.contains(p)) {
          eq({{no + q, 1.0}, {k, 1.0}}, p.z(), w(k) ? seen : estimated);  // on the surface
          break;
        }
      }
    }
  };
  rests(false, on_start, in_start);
  rests(true, on_end, in_end);
  for (Eigen::Index q = 0; q < np; ++q)
    eq({{no + q, 1.0}}, scene.places[static_cast<std::size_t>(q)].region.min.z(), surface_prior);
  for (Eigen::Index k = 0; k < no; ++k) eq({{k, 1.0}}, 0.03, size_prior);
  Eigen::SparseMatrix<double> N(no + np, no + np);
  N.setFromTriplets(normal.begin(), normal.end());  // duplicates are summed
  // Positive definite: every unknown has a prior row.
  const Eigen::VectorXd x = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>(N).solve(rhs);
  for (Eigen::Index k = 0; k < no; ++k)
    scene.objects[static_cast<std::size_t>(k)].half_height = std::clamp(x[k], 0.005, 0.5);
  for (Eigen::Index q = 0; q < np; ++q) scene.places[static_cast<std::size_t>(q)].surface = x[no + q];
}
#else
    ;
#endif

/// The arm a plan's arm object names: "left-arm" / "right-arm" (two hands; "left-arm-1" when an
/// object took the name, see tidy_problem); nullopt for "arm".
HIFES_INLINE std::optional<Arm> named_arm(const std::string& n)
#if HIFES_BODIES
{
  if (n.rfind("left-arm", 0) == 0) return Arm::Left;
  if (n.rfind("right-arm", 0) == 0) return Arm::Right;
  return std::nullopt;
}
#else
    ;
#endif

HIFES_INLINE double wrap_angle(double a)
#if HIFES_BODIES
{
  constexpr double pi = 3.14159265358979323846;
  while (a > pi) a -= 2 * pi;
  while (a < -pi) a += 2 * pi;
  return a;
}
#else
    ;
#endif

/// True when the base's footprint at @p b keeps @p gap from the footprint of @p r (separating axes).
HIFES_INLINE bool footprint_clear(const BasePose& b, const Place<double>& r, double gap)
#if HIFES_BODIES
{
  const Eigen::Vector2d fx(std::cos(b.yaw), std::sin(b.yaw)), fy(-fx.y(), fx.x());
  std::array<Eigen::Vector2d, 4> box;
  std::size_t i = 0;
  for (const double ax : {AeroBase::foot_front, -AeroBase::foot_back})
    for (const double ay : {AeroBase::foot_half_width, -AeroBase::foot_half_width})
      box[i++] = Eigen::Vector2d(b.x, b.y) + ax * fx + ay * fy;
  const std::array<Eigen::Vector2d, 4> rect = {
      Eigen::Vector2d(r.min.x() - gap, r.min.y() - gap), Eigen::Vector2d(r.max.x() + gap, r.min.y() - gap),
      Eigen::Vector2d(r.max.x() + gap, r.max.y() + gap), Eigen::Vector2d(r.min.x() - gap, r.max.y() + gap)};
  for (const Eigen::Vector2d& axis : {Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1), fx, fy}) {
    double a0 = std::numeric_limits<double>::infinity(), a1 = -a0, b0 = a0, b1 = -a0;
    for (const auto& p : box) a0 = std::min(a0, axis.dot(p)), a1 = std::max(a1, axis.dot(p));
    for (const auto& p : rect) b0 = std::min(b0, axis.dot(p)), b1 = std::max(b1, axis.dot(p));
    if (a1 <= b0 || b1 <= a0) return true;  // a separating axis
  }
  return false;
}
#else
    ;
#endif

/// True when the robot at @p b keeps opt.clearance from every place: its upper body (a vertical
/// cylinder of AeroBase::torso_radius around body_link) from each place's footprint, and its
/// wheel base from the footprint of each place that reaches lower than the wheel base's top (or
/// of every place, without opt.base_under_places).
HIFES_INLINE bool clear_of_places(const BasePose& b, const MotionScene& scene, const ScenePlace& also,
                                  const MotionOptions& opt)
#if HIFES_BODIES
{
  const auto check = [&](const ScenePlace& p) {
    const auto& r = p.region;
    const double dx = std::max({r.min.x() - b.x, 0.0, b.x - r.max.x()}),
                 dy = std::max({r.min.y() - b.y, 0.0, b.y - r.max.y()});
    if (std::hypot(dx, dy) < AeroBase::torso_radius + opt.clearance - 1e-9) return false;
    const bool under = opt.base_under_places && r.min.z() - opt.floor_z >= AeroBase::base_top + opt.clearance;
    return under || footprint_clear(b, r, opt.clearance - 1e-9);
  };
  for (const auto& p : scene.places)
    if (!check(p)) return false;
  return check(also);
}
#else
    ;
#endif

/// Where a step's grasp point may sit in body_link for the base search: forward (m), sideways
/// toward the arm (m), and above body_link (m). Read off the reach maps of the grasp frame
/// approaching from above with all three waypoints of a step (docs/motion.md, "Reach").
HIFES_INLINE const std::array<std::array<double, 3>, 10>& stances()
#if HIFES_BODIES
{
  static const std::array<std::array<double, 3>, 10> s = {{{0.25, 0.25, -0.15},
                                                           {0.30, 0.20, -0.10},
                                                           {0.20, 0.40, -0.15},
                                                           {0.25, 0.50, -0.05},
                                                           {0.40, 0.15, -0.05},
                                                           {0.20, 0.60, -0.05},
                                                           {0.05, 0.70, -0.03},
                                                           {0.25, 0.50, 0.03},
                                                           {0.25, 0.45, 0.05},
                                                           {0.10, 0.70, 0.02}}};
  return s;
}
#else
    ;
#endif

/// Reach envelope of one arm in body_link, measured with the IK (docs/motion.md): how far the
/// grasp frame, approaching from above, gets from the shoulder, and how far above and below
/// body_link. A loose filter before IK, never a reason to report "reachable".
struct Envelope {
  static constexpr double radius = 0.80, above = 0.14, below = 0.36;
  static constexpr double shoulder_x = -0.01815, shoulder_y = 0.194;
  static constexpr double lateral = 0.71;  ///< furthest sideways reach of a whole step from body_link
};

HIFES_INLINE bool in_envelope(const Eigen::Vector3d& body_p, Arm arm)
#if HIFES_BODIES
{
  const double sy = arm == Arm::Right ? -Envelope::shoulder_y : Envelope::shoulder_y;
  const double h = std::hypot(body_p.x() - Envelope::shoulder_x, body_p.y() - sy);
  const bool side = arm == Arm::Right ? body_p.y() < 0.15 : body_p.y() > -0.15;
  return side && h <= Envelope::radius && body_p.z() <= Envelope::above && body_p.z() >= -Envelope::below;
}
#else
    ;
#endif

}  // namespace detail

/// @brief The scene of a demonstration for the motion planner: start and end of each object
/// (the inference's estimates at the first and last frame), its half height, and each place's
/// surface height, estimated together by least squares from how the objects rest at the first
/// and the last frame (docs/motion.md, "Sizes and surfaces").
template <typename Scalar>
[[nodiscard]] MotionScene motion_scene(const ObserveResult& r, const TrackSequence<Scalar>& seq) {
  MotionScene s;
  HIFES_REQUIRE(r.state.frame_count() > 0, "the observation has no frame");
  for (std::size_t k = 0; k < r.objects.size(); ++k) {
    SceneObject o;
    o.name = r.objects[k];
    o.start = r.state.estimate(k, 0);
    o.end = r.state.estimate(k, r.state.frame_count() - 1);
    o.start_seen = r.state.rec(static_cast<ObjectIndex>(k), 0);
    o.end_seen = r.state.rec(static_cast<ObjectIndex>(k), r.state.frame_count() - 1);
    s.objects.push_back(o);
  }
  for (const auto& p : seq.places()) {
    Place<double> d{p.name, p.min.template cast<double>(), p.max.template cast<double>()};
    s.places.push_back({d, d.min.z()});
  }
  const TidyState start = first_frame_state(r, seq);
  std::vector<std::pair<std::string, std::string>> on0(start.on.begin(), start.on.end()),
      in0(start.in.begin(), start.in.end()), on1, in1;
  for (const auto& g : r.task.goals) {
    if (!g.other) continue;
    (g.kind == GoalKind::On ? on1 : in1).emplace_back(r.objects[g.object], r.objects[*g.other]);
    s.objects[g.object].end_on_surface = false;
  }
  detail::estimate_sizes(s, on0, on1, in0, in1);
  return s;
}

namespace detail {

// The names and points of a step's three waypoints: pre-grasp, grasp, lift (or pre-place,
// place, release) at @p above_before over, at and @p above_after over @p grasp.
struct StepWaypoints {
  std::array<const char*, 3> names;
  std::array<Eigen::Vector3d, 3> points;
  StepWaypoints(StepKind kind, const Eigen::Vector3d& grasp, double above_before, double above_after)
      : names(kind == StepKind::Pick ? std::array<const char*, 3>{"pre-grasp", "grasp", "lift"}
                                     : std::array<const char*, 3>{"pre-place", "place", "release"}),
        points{grasp + Eigen::Vector3d(0, 0, above_before), grasp,
               grasp + Eigen::Vector3d(0, 0, above_after)} {}
};

// Metres rounded to the millimetre, as the reasons print them.
inline std::string rounded_metres(double v) { return format_rounded(v, 3); }

// An unreachable step: status, reason, the previous base (or the origin) and the waypoints with
// no joints, so that the output says where they were.
HIFES_INLINE StepMotion unreached_step(StepMotion m, ReachStatus why, std::string reason,
                                       const StepWaypoints& wp, const Eigen::Isometry3d& down,
                                       const std::optional<BasePose>& previous, const MotionOptions& opt)
#if HIFES_BODIES
{
  m.status = why;
  m.reason = std::move(reason);
  m.base = previous ? *previous : BasePose{};
  m.waypoints.clear();
  const Eigen::Isometry3d world_T_body = m.base.body(opt.floor_z);
  for (std::size_t k = 0; k < 3; ++k) {
    Waypoint w;
    w.name = wp.names[k];
    w.world = world_T_body * down;
    w.world.translation() = wp.points[k];
    w.body = world_T_body.inverse() * w.world;
    w.ik.q = Eigen::VectorXd::Zero(8);
    m.waypoints.push_back(w);
  }
  return m;
}
#else
    ;
#endif

// Candidate base poses in the order step_motion() tries them: for each edge of the place, each
// stance (where the grasp point sits in body_link: forward, sideways to the arm, height) with the
// body turned so that the grasp point lies straight in from the edge, clear of every place and
// with the waypoints in the arm's envelope; sorted by base motion from the previous pose (none
// for the first step), then the nearer edge and the more comfortable stance; the previous pose
// first when it is usable.
HIFES_INLINE std::vector<BasePose> candidate_bases(const MotionScene& scene, const ScenePlace& place, Arm arm,
                                                   const Eigen::Vector3d& grasp, const StepWaypoints& wp,
                                                   const std::optional<BasePose>& previous,
                                                   const MotionOptions& opt)
#if HIFES_BODIES
{
  const Eigen::Vector2d home = previous ? Eigen::Vector2d(previous->x, previous->y) : Eigen::Vector2d::Zero();
  const double home_yaw = previous ? previous->yaw : 0.0,
               home_h = previous ? previous->height : AeroBase::body_max();
  const auto cost = [&](const BasePose& b, double edge_distance, std::size_t stance) {
    const double motion = previous ? (Eigen::Vector2d(b.x, b.y) - home).norm() +
                                         0.25 * std::abs(wrap_angle(b.yaw - home_yaw)) +
                                         0.5 * std::abs(b.height - home_h)
                                   : 0.0;
    return motion + 0.3 * edge_distance + 0.01 * static_cast<double>(stance);
  };
  const double sgn = arm == Arm::Right ? -1.0 : 1.0;  // the arm's side in body_link
  const double hi = AeroBase::body_max(), lo = AeroBase::body_min();
  std::vector<std::pair<double, BasePose>> cands;
  const auto usable = [&](const BasePose& b) {
    if (!clear_of_places(b, scene, place, opt)) return false;
    const Eigen::Isometry3d inv = b.body(opt.floor_z).inverse();
    for (const auto& p : wp.points)
      if (!in_envelope(inv * p, arm)) return false;
    return true;
  };
  const std::array<Eigen::Vector2d, 4> normals = {Eigen::Vector2d(-1, 0), Eigen::Vector2d(1, 0),
                                                  Eigen::Vector2d(0, -1), Eigen::Vector2d(0, 1)};
  for (const auto& n : normals) {
    const double edge_distance = n.x() < 0   ? grasp.x() - place.region.min.x()
                                 : n.x() > 0 ? place.region.max.x() - grasp.x()
                                 : n.y() < 0 ? grasp.y() - place.region.min.y()
                                             : place.region.max.y() - grasp.y();
    for (std::size_t si = 0; si < stances().size(); ++si) {
      const auto& st = stances()[si];
      BasePose b;
      const double alpha = std::atan2(sgn * st[1], st[0]);  // the grasp point's bearing in body_link
      b.yaw = wrap_angle(std::atan2(-n.y(), -n.x()) - alpha);
      const double reach = std::hypot(st[0], st[1]);
      b.x = grasp.x() + reach * n.x();
      b.y = grasp.y() + reach * n.y();
      b.height = std::clamp(grasp.z() - opt.floor_z - st[2], lo, hi);
      // a stance holds only near its own height: the lifter may not reach it
      if (std::abs(grasp.z() - opt.floor_z - b.height - st[2]) > 0.04) continue;
      if (usable(b)) cands.emplace_back(cost(b, std::max(0.0, edge_distance), si), b);
    }
  }
  std::stable_sort(cands.begin(), cands.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  if (previous && usable(*previous)) cands.insert(cands.begin(), {0.0, *previous});
  std::vector<BasePose> out;
  for (const auto& c : cands) out.push_back(c.second);
  return out;
}
#else
    ;
#endif

// The three waypoints solved with IK from base @p b, each grasp frame approaching from above and
// turned about the vertical by the first of 0, ±0.5 ... ±2.5, 3.0 rad that IK reaches; stops at
// the first waypoint none reaches. Counts the IK calls in @p ik_calls.
HIFES_INLINE std::vector<Waypoint> solve_waypoints(const Chain<double>& chain, const BasePose& b,
                                                   const StepWaypoints& wp, const Eigen::Isometry3d& down,
                                                   const Eigen::VectorXd& seed, const MotionOptions& opt,
                                                   int& ik_calls)
#if HIFES_BODIES
{
  const std::array<double, 12> turns = {0.0, 0.5, -0.5, 1.0, -1.0, 1.5, -1.5, 2.0, -2.0, 2.5, -2.5, 3.0};
  const Eigen::Isometry3d world_T_body = b.body(opt.floor_z), body_T_world = world_T_body.inverse();
  std::vector<Waypoint> ws;
  Eigen::VectorXd q = seed;
  for (std::size_t k = 0; k < 3; ++k) {
    Waypoint w;
    w.name = wp.names[k];
    for (const double t : turns) {
      w.body = Eigen::Isometry3d(Eigen::AngleAxisd(t, Eigen::Vector3d::UnitZ())) * down;
      w.body.translation() = body_T_world * wp.points[k];
      w.ik = solve_ik(chain, w.body, q, opt.ik);
      ++ik_calls;
      if (w.ik.ok()) break;
    }
    w.world = world_T_body * w.body;
    ws.push_back(w);
    if (!w.ik.ok()) break;
    q = w.ik.q;
  }
  return ws;
}
#else
    ;
#endif

// Why no base pose reached the step, from the geometry: too high, too low, too far in from the
// place's edges, or (none of these) no IK solution from the @p tried poses.
HIFES_INLINE std::pair<ReachStatus, std::string> why_unreachable(const ScenePlace& place,
                                                                 const Eigen::Vector3d& grasp,
                                                                 const StepWaypoints& wp, int tried,
                                                                 const MotionOptions& opt)
#if HIFES_BODIES
{
  const auto& points = wp.points;
  const double hi = AeroBase::body_max(), lo = AeroBase::body_min();
  const double top = std::max({points[0].z(), points[1].z(), points[2].z()}) - opt.floor_z;
  const double bottom = std::min({points[0].z(), points[1].z(), points[2].z()}) - opt.floor_z;
  const double depth = std::min({grasp.x() - place.region.min.x(), place.region.max.x() - grasp.x(),
                                 grasp.y() - place.region.min.y(), place.region.max.y() - grasp.y()});
  // The body gets as near the edge as the upper body allows, or the wheel base where it must stay out.
  const bool base_out =
      !opt.base_under_places || place.region.min.z() - opt.floor_z < AeroBase::base_top + opt.clearance;
  const double max_depth =
      Envelope::lateral - (base_out ? AeroBase::foot_half_width : AeroBase::torso_radius) - opt.clearance;
  if (top > hi + Envelope::above)
    return {ReachStatus::TooHigh, "too high: " + rounded_metres(top) +
                                      " m above the floor; the grasp frame reaches " +
                                      rounded_metres(hi + Envelope::above) + " m"};
  if (bottom < lo - Envelope::below)
    return {ReachStatus::TooLow, "too low: " + rounded_metres(bottom) +
                                     " m above the floor; the grasp frame reaches down to " +
                                     rounded_metres(lo - Envelope::below) + " m"};
  if (depth > max_depth)
    return {ReachStatus::TooDeep, "too far inside " + place.region.name + ": " + rounded_metres(depth) +
                                      " m from its nearest edge; the arm reaches " +
                                      rounded_metres(max_depth) + " m in from an edge"};
  if (tried == 0)  // every candidate pose failed before IK: none keeps the three points in reach
    return {ReachStatus::NoSolution,
            "no base pose clear of the places keeps all three waypoints (" + rounded_metres(bottom) + " to " +
                rounded_metres(top) +
                " m above the floor) within the arm's reach at a body height the lifter " + "can take"};
  return {ReachStatus::NoSolution,
          "no base pose of the " + std::to_string(tried) + " tried lets IK reach all three waypoints"};
}
#else
    ;
#endif

}  // namespace detail

/// @brief The motion of one step: a base pose and three waypoints around the grasp point @p grasp
/// (world): @p above_before m above it first (pre-grasp or pre-place), then @p grasp, then
/// @p above_after m above it (lift or release-and-retreat), all with the bound @p arm.
///
/// Base poses tried: @p previous first (no motion), then poses standing outside each edge of
/// @p place's footprint (facing it, turned 45° and 90° to bring @p arm nearer), at a comfortable
/// and at a far reach and four body heights, clear of every place in @p scene, in order of
/// base motion from @p previous (from the world origin when there is none); at most
/// opt.max_bases of them with IK. The grasp frame approaches from above, turned about the
/// vertical by the first of 0, ±0.5 ... ±2.5, 3.0 rad that IK reaches.
/// @param scene every place (the base keeps clear of all of them)
/// @param place the place the step works at
/// @param kind pick (pre-grasp, grasp, lift) or place (pre-place, place, release)
/// @param arm the bound arm
/// @param grasp the grasp point, world frame
/// @param above_before height of the first waypoint above @p grasp (m)
/// @param above_after height of the last waypoint above @p grasp (m)
/// @param previous the base pose of the previous step, if any
/// @param seed the arm's joints to start IK from (its last solution, or zeros)
/// @param opt clearances, search bound and IK settings
[[nodiscard]] HIFES_INLINE StepMotion step_motion(const MotionScene& scene, const ScenePlace& place,
                                                  StepKind kind, Arm arm, const Eigen::Vector3d& grasp,
                                                  double above_before, double above_after,
                                                  const std::optional<BasePose>& previous,
                                                  const Eigen::VectorXd& seed, const MotionOptions& opt = {})
#if HIFES_BODIES
{
  HIFES_REQUIRE(grasp.allFinite() && std::isfinite(above_before) && std::isfinite(above_after),
                "the step's target is not finite");
  StepMotion m;
  m.kind = kind;
  m.arm = arm;
  m.place = place.region.name;
  const Chain<double> chain = aero_arm<double>(arm, Tip::Grasp);
  const Eigen::Isometry3d down =
      chain.forward(Eigen::VectorXd::Zero(8));  // approach pointing down, body frame
  const detail::StepWaypoints wp(kind, grasp, above_before, above_after);
  const double surface = place.surface;
  if (grasp.z() < surface - 1e-3) {
    return detail::unreached_step(m, ReachStatus::Surface,
                                  "through the surface of " + place.region.name + ": the grasp point is " +
                                      detail::rounded_metres(surface - grasp.z()) + " m below it",
                                  wp, down, previous, opt);
  }
  const auto cands = detail::candidate_bases(scene, place, arm, grasp, wp, previous, opt);
  int tried = 0;
  for (const auto& b : cands) {  // with IK, in order
    if (tried++ >= opt.max_bases) break;
    auto ws = detail::solve_waypoints(chain, b, wp, down, seed, opt, m.ik_calls);
    if (ws.size() == 3 && ws.back().ik.ok()) {
      m.base = b;
      m.waypoints = std::move(ws);
      m.status = ReachStatus::Ok;
      return m;
    }
  }
  auto [why, reason] = detail::why_unreachable(
      place, grasp, wp, std::min<int>(static_cast<int>(cands.size()), opt.max_bases), opt);
  return detail::unreached_step(m, why, std::move(reason), wp, down, previous, opt);
}
#else
    ;
#endif

namespace detail {

#if HIFES_BODIES
// The work of plan_motion(): where each item is as the plan goes, who holds what, and each
// step's target and motion. Its functions are plan_motion()'s phases: a step's target, its
// solve, the arm choice and the commit.
class MotionPlanner {
 public:
  MotionPlanner(const plan::Task& task, const std::vector<plan::ActionId>& plan, const MotionScene& scene,
                const MotionOptions& opt)
      : task_(task), plan_(plan), scene_(scene), opt_(opt) {
    for (const auto& o : scene.objects) pos_[o.name] = o.start;
  }

  MotionPlan run() {
    MotionPlan out;
    for (std::size_t i = 0; i < plan_.size(); ++i) {
      const auto& a = task_.actions[plan_[i]];
      if (a.name == "move") continue;
      HIFES_REQUIRE(a.args.size() >= 4,
                    "plan step " + std::to_string(i + 1) + " (" + a.text() + ") is not a tidying action");
      std::optional<std::pair<StepMotion, Target>> tried;  // the arm choice's solve of this step
      const Arm arm = choose_arm(i, tried);
      auto [m, t] = tried ? std::move(*tried) : solve(i, arm, base_);
      m.base_moved = !base_ || *base_ != m.base;
      if (m.reachable()) {
        base_ = m.base;
        last_q_[arm == Arm::Right ? 0 : 1] = m.waypoints.back().ik.q;
      }
      commit(a, arm, t);
      out.steps.push_back(std::move(m));
    }
    return out;
  }

 private:
  // Where a step takes the object and its grasp point, from where things are now.
  struct Target {
    StepKind kind;
    Eigen::Vector3d centre, grasp;
    double before, after;
  };

  static bool is_pick(const std::string& n) {
    return n == "hold" || n == "take-from-obj" || n == "take-out-of-obj";
  }
  const ScenePlace& place_of(const std::string& n) const {
    const auto* p = scene_.place(n);
    if (p == nullptr) fail_precondition("plan_motion", "unknown place '" + n + "'");
    return *p;
  }
  Eigen::Vector3d& at(const std::string& o) {
    const auto it = pos_.find(o);
    if (it == pos_.end()) fail_precondition("plan_motion", "no position for item '" + o + "'");
    return it->second;
  }
  double half(const std::string& o) {
    (void)at(o);  // a scene object: checked, with its message
    return scene_.object(o)->half_height;
  }

  Target target_of(std::size_t i) {
    const auto& a = task_.actions[plan_[i]];
    const std::string& o = a.args.at(1);
    const ScenePlace& pl = place_of(a.args.back());
    const double c = half(o);
    const double g = std::max(0.0, c - opt_.grasp_depth);
    Target t{StepKind::Pick, at(o), {}, opt_.approach, opt_.lift};
    if (is_pick(a.name)) {
      if (a.name == "take-out-of-obj") {
        const std::string& u = a.args.at(3);
        const double rim = at(u).z() + half(u);
        t.after = std::max(opt_.lift, rim + opt_.rim_clearance - (t.centre.z() - c));
      }
      t.grasp = t.centre + Eigen::Vector3d(0, 0, g);
      return t;
    }
    t.kind = StepKind::Place;
    if (a.name == "place") {
      const auto* so = scene_.object(o);
      const Eigen::Vector3d end = so ? so->end : t.centre;
      const bool xy_in = end.x() >= pl.region.min.x() && end.x() <= pl.region.max.x() &&
                         end.y() >= pl.region.min.y() && end.y() <= pl.region.max.y();
      const Eigen::Vector3d mid = 0.5 * (pl.region.min + pl.region.max);
      t.centre = Eigen::Vector3d(xy_in ? end.x() : mid.x(), xy_in ? end.y() : mid.y(), pl.surface + c);
      if (so && so->end_on_surface && pl.region.contains(end)) t.centre = end;
    } else {
      const std::string& u = a.args.at(3);
      const Eigen::Vector3d pu = at(u);
      const double cu = half(u);
      if (a.name.rfind("place-on", 0) == 0) {
        t.centre = pu + Eigen::Vector3d(0, 0, cu + c);
      } else {  // put-into-obj, put-into-storage
        t.centre = Eigen::Vector3d(pu.x(), pu.y(), pu.z() - cu + c + opt_.inside_floor);
        t.before = std::max(opt_.approach, pu.z() + cu + opt_.rim_clearance - (t.centre.z() - c));
      }
    }
    const auto off = offset_.find(o);
    t.grasp = t.centre + Eigen::Vector3d(0, 0, off != offset_.end() ? off->second : g);
    return t;
  }

  std::pair<StepMotion, Target> solve(std::size_t i, Arm arm, const std::optional<BasePose>& from) {
    const auto& a = task_.actions[plan_[i]];
    const Target t = target_of(i);
    StepMotion m = step_motion(scene_, place_of(a.args.back()), t.kind, arm, t.grasp, t.before, t.after, from,
                               last_q_[arm == Arm::Right ? 0 : 1], opt_);
    m.step = i;
    m.action = a.text();
    m.object = a.args.at(1);
    return std::make_pair(m, t);
  }

  // The step that releases what step @p i picks up, if any.
  std::optional<std::size_t> release_of(std::size_t i) const {
    const auto& a = task_.actions[plan_[i]];
    for (std::size_t j = i + 1; j < plan_.size(); ++j) {
      const auto& b = task_.actions[plan_[j]];
      if (b.name != "move" && !is_pick(b.name) && b.args.at(1) == a.args.at(1) &&
          b.args.at(2) == a.args.at(2))
        return j;
    }
    return std::nullopt;
  }

  // The arm of step @p i: the one the plan names; at a pick with one arm, the arm on the object's
  // side, unless only the other one reaches both ends of the carry (its solve of the step is
  // kept in @p tried); at a release, the arm that holds it.
  Arm choose_arm(std::size_t i, std::optional<std::pair<StepMotion, Target>>& tried) {
    const auto& a = task_.actions[plan_[i]];
    const std::string& o = a.args.at(1);
    if (const auto named = named_arm(a.args.at(2))) return *named;
    if (!is_pick(a.name)) {
      const auto it = bound_.find(o);
      HIFES_REQUIRE(it != bound_.end(), "plan step " + std::to_string(i + 1) + " (" + a.text() +
                                            ") releases an object no step picked up");
      return it->second;
    }
    const Eigen::Vector3d local =
        (base_ ? base_->body(opt_.floor_z) : BasePose{}.body(opt_.floor_z)).inverse() * at(o);
    const Arm side = local.y() < 0 ? Arm::Right : Arm::Left;
    Arm arm = side;
    const auto rel = release_of(i);
    const auto both = [&](Arm cand) {
      tried = solve(i, cand, base_);
      const auto& [pick, t] = *tried;
      if (!pick.reachable()) return false;
      if (!rel) return true;
      offset_[o] = t.grasp.z() - t.centre.z();  // held as picked; nothing else moves before its release
      const bool put = solve(*rel, cand, pick.base).first.reachable();
      offset_.erase(o);
      return put;
    };
    if (!both(side)) {
      const Arm other = side == Arm::Right ? Arm::Left : Arm::Right;
      if (both(other)) arm = other;
    }
    if (tried->first.arm != arm) tried.reset();
    return arm;
  }

  // Who holds what, and where things now are: a release moves what rides on or in the object
  // (and on or in those) along.
  void commit(const plan::GroundAction& a, Arm arm, const Target& t) {
    const std::string& o = a.args.at(1);
    if (is_pick(a.name)) {
      bound_[o] = arm;
      offset_[o] = t.grasp.z() - t.centre.z();
      carrier_.erase(o);
      return;
    }
    bound_.erase(o);
    offset_.erase(o);
    const Eigen::Vector3d shift = t.centre - at(o);
    at(o) = t.centre;
    std::vector<std::string> frontier = {o};
    for (std::size_t f = 0; f < frontier.size() && f <= carrier_.size(); ++f) {
      for (const auto& [rider, c] : carrier_) {
        if (c == frontier[f] && std::find(frontier.begin(), frontier.end(), rider) == frontier.end()) {
          at(rider) += shift;
          frontier.push_back(rider);
        }
      }
    }
    if (a.name != "place") carrier_[o] = a.args.at(3);
  }

  const plan::Task& task_;
  const std::vector<plan::ActionId>& plan_;
  const MotionScene& scene_;
  const MotionOptions& opt_;
  std::map<std::string, Eigen::Vector3d> pos_;  // where each item is as the plan goes
  std::map<std::string, std::string> carrier_;  // rider -> carrier
  std::map<std::string, Arm> bound_;            // held object -> arm
  std::map<std::string, double> offset_;        // held object -> grasp point above its centre
  std::array<Eigen::VectorXd, 2> last_q_ = {Eigen::VectorXd::Zero(8), Eigen::VectorXd::Zero(8)};
  std::optional<BasePose> base_;
};
#endif

}  // namespace detail

/// @brief The motion for every object-handling step of @p plan (docs/motion.md).
///
/// Arms: with two hands (the plan's arms are `left-arm` and `right-arm`) each is that real arm;
/// with one (`arm`), each object is bound at its pick to the arm on its side in the current base
/// frame, unless only the other arm reaches both its pick and its release; the bound arm holds it
/// until it is released. Objects start at the scene's start positions and go where the plan puts
/// them; what rides on or in a carried object moves with it. Targets: `place` at the place
/// where the demonstration left the object when that is in the place (else the middle of the
/// place), on its surface; `place-on-*` on top of the lower object; `put-into-*` inside the
/// container, on its bottom.
/// @throws InvalidArgument on an unknown place or item of the plan.
[[nodiscard]] HIFES_INLINE MotionPlan plan_motion(const plan::Task& task,
                                                  const std::vector<plan::ActionId>& plan,
                                                  const MotionScene& scene, const MotionOptions& opt = {})
#if HIFES_BODIES
{
  return detail::MotionPlanner(task, plan, scene, opt).run();
}
#else
    ;
#endif

/// @brief The motion as text for people: per step its plan line and arm, a `base` line when the
/// base moves, and each waypoint with its body_link target and joints (or why it is unreachable).
HIFES_INLINE void write_motion_text(std::ostream& out, const plan::Task& task,
                                    const std::vector<plan::ActionId>& plan, const MotionPlan& motion)
#if HIFES_BODIES
{
  const auto num = [](double v, int digits) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return std::string(buf);
  };
  out << "# motion: arm, base pose (x y on the floor m, yaw rad, body_link height m, lifter rad), and per "
         "waypoint\n"
      << "# the grasp frame's target in body_link (m) and the 8 joints in chain order (rad); "
         "docs/motion.md\n";
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const auto* m = motion.at_step(i);
    std::string line = paper_form(task.actions[plan[i]]);
    if (m == nullptr) {
      out << line << '\n';
      continue;
    }
    if (m->base_moved && m->reachable()) {
      out << "  base " << num(m->base.x, 3) << ' ' << num(m->base.y, 3) << ' ' << num(m->base.yaw, 3)
          << "  height " << num(m->base.height, 3) << "  lifter " << num(m->base.lifter(), 3) << '\n';
    }
    out << line << "  " << to_string(m->arm) << " arm"
        << (m->reachable() ? "" : "  UNREACHABLE: " + m->reason) << '\n';
    for (const auto& w : m->waypoints) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "  %-9s at %7.3f %7.3f %7.3f  ", w.name.c_str(),
                    w.body.translation().x(), w.body.translation().y(), w.body.translation().z());
      out << buf;
      if (w.ik.ok()) {
        out << 'q';
        for (Eigen::Index j = 0; j < w.ik.q.size(); ++j) out << ' ' << num(w.ik.q[j], 5);
      } else {
        out << "unreachable";
      }
      out << '\n';
    }
  }
}
#else
    ;
#endif

/// @brief The motion as one JSON object, format "hifes-motion-1" (docs/motion.md, "JSON").
HIFES_INLINE void write_motion_json(std::ostream& out, const plan::Task& task,
                                    const std::vector<plan::ActionId>& plan, const MotionPlan& motion,
                                    const MotionOptions& opt = {})
#if HIFES_BODIES
{
  const auto num = [](double v) { return detail::format_number(v); };
  const auto vec = [&](const Eigen::Vector3d& v) {
    return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]";
  };
  const auto pose = [&](const Eigen::Isometry3d& T) {
    Eigen::Quaterniond q(T.linear());
    q.normalize();
    if (q.w() < 0) q.coeffs() *= -1.0;
    return "{\"position\": " + vec(T.translation()) + ", \"quaternion_wxyz\": [" + num(q.w()) + ", " +
           num(q.x()) + ", " + num(q.y()) + ", " + num(q.z()) + "]}";
  };
  out << "{\n  \"format\": \"hifes-motion-1\",\n  \"floor_z\": " << num(opt.floor_z)
      << ",\n  \"ok\": " << (motion.ok() ? "true" : "false")
      << ",\n  \"unreachable\": " << motion.unreachable() << ",\n  \"joint_names\": {";
  for (const Arm arm : {Arm::Right, Arm::Left}) {
    const auto chain = aero_arm<double>(arm, Tip::Grasp);
    out << (arm == Arm::Right ? "" : ", ") << detail::json_string(to_string(arm)) << ": [";
    bool first = true;
    for (const auto& j : chain.joints()) {
      if (j.type == JointType::Fixed) continue;
      out << (first ? "" : ", ") << detail::json_string(j.name);
      first = false;
    }
    out << ']';
  }
  out << "},\n  \"steps\": [";
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const auto& a = task.actions[plan[i]];
    const auto* m = motion.at_step(i);
    out << (i ? ",\n" : "\n") << "    {\"step\": " << i << ", \"action\": " << detail::json_string(a.text())
        << ", \"kind\": ";
    if (m == nullptr) {
      out << "\"move\", \"object\": null, \"place\": " << detail::json_string(a.args.back())
          << ", \"arm\": null, \"base\": null, \"status\": \"ok\", \"reason\": null, \"ik_calls\": 0, "
             "\"waypoints\": []}";
      continue;
    }
    out << detail::json_string(to_string(m->kind)) << ", \"object\": " << detail::json_string(m->object)
        << ", \"place\": " << detail::json_string(m->place)
        << ", \"arm\": " << detail::json_string(to_string(m->arm)) << ", \"base\": ";
    if (m->reachable()) {
      out << "{\"x\": " << num(m->base.x) << ", \"y\": " << num(m->base.y)
          << ", \"yaw\": " << num(m->base.yaw) << ", \"body_height\": " << num(m->base.height)
          << ", \"ankle_joint\": " << num(m->base.lifter()) << ", \"knee_joint\": " << num(-m->base.lifter())
          << ", \"moved\": " << (m->base_moved ? "true" : "false") << "}";
    } else {
      out << "null";
    }
    out << ", \"status\": " << detail::json_string(to_string(m->status))
        << ", \"reason\": " << (m->reason.empty() ? std::string("null") : detail::json_string(m->reason))
        << ", \"ik_calls\": " << m->ik_calls << ",\n     \"waypoints\": [";
    for (std::size_t k = 0; k < m->waypoints.size(); ++k) {
      const auto& w = m->waypoints[k];
      out << (k ? ",\n" : "\n") << "       {\"name\": " << detail::json_string(w.name) << ", \"frame\": \""
          << (m->arm == Arm::Right ? "r" : "l") << "_eef_grasp_link\", \"world\": " << pose(w.world)
          << ", \"body_link\": " << pose(w.body) << ", \"joints\": ";
      if (w.ik.ok()) {
        out << '[';
        for (Eigen::Index j = 0; j < w.ik.q.size(); ++j) out << (j ? ", " : "") << num(w.ik.q[j]);
        out << "], \"position_error\": " << num(w.ik.position_error)
            << ", \"rotation_error\": " << num(w.ik.rotation_error) << '}';
      } else {
        out << "null, \"position_error\": null, \"rotation_error\": null}";
      }
    }
    out << "]}";
  }
  out << "\n  ]\n}\n";
}
#else
    ;
#endif

}  // namespace hifes
