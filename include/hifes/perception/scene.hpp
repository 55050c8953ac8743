// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The geometry of the renderer: where Aero stands and looks (its head camera), and the
/// solids of a tidying scene with their ray hits.
///
/// Camera: aero_camera() puts the optical frame where Aero's head chain puts it
/// (aero_head_camera()) for a body_link pose and neck angles; by default the robot stands back
/// from the table with its lifter lowered and looks between the table and the shelf
/// (docs/perception.md). While the script's tracker model has a frame-out, the neck yaws away.

#include <hifes/detail/extern_template.hpp>
#include <hifes/errors.hpp>
#include <hifes/motion/aero.hpp>
#include <hifes/perception/image.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace hifes::perception {

/// @brief Where Aero stands and looks.
struct AeroView {
  Eigen::Vector3d body = Eigen::Vector3d(-0.70, 0.45, 0.95);  ///< body_link position, world (facing +x)
  /// If set, the neck yaw and pitch are solved so that the optical axis passes through it.
  std::optional<Eigen::Vector3d> look_at = Eigen::Vector3d(0.65, 0.55, 0.85);
  double neck_y = 0.0;  ///< neck yaw (rad), used when look_at is not set
  double neck_p = 0.0;  ///< neck pitch (rad), used when look_at is not set
  double neck_r = 0.0;  ///< neck roll (rad), used when look_at is not set
};

/// @brief The camera of Aero's head for @p view, with @p extra_yaw added to the neck yaw (to look
/// away). Neck angles are clamped to their limits. @throws InvalidArgument on a non-finite view.
[[nodiscard]] HIFES_INLINE Camera aero_camera(const AeroView& view, const Intrinsics& k,
                                              double extra_yaw = 0.0)
#if HIFES_BODIES
{
  HIFES_REQUIRE(view.body.allFinite() && std::isfinite(view.neck_y) && std::isfinite(view.neck_p) &&
                    std::isfinite(view.neck_r) && std::isfinite(extra_yaw) &&
                    (!view.look_at || view.look_at->allFinite()),
                "the camera view must be finite");
  k.check();
  const auto head = aero_head_camera<double>();
  Eigen::Isometry3d world_T_body = Eigen::Isometry3d::Identity();
  world_T_body.translation() = view.body;
  const Eigen::VectorXd lo = head.lower(), hi = head.upper();
  Eigen::VectorXd q(3);
  q << view.neck_y, view.neck_p, view.neck_r;
  if (view.look_at) {
    q.setZero();
    for (int it = 0; it < 50; ++it) {
      const Eigen::Vector3d p = (world_T_body * head.forward(q)).inverse() * *view.look_at;
      if (p.z() <= 0.0) {
        q[0] += 0.5;  // behind: turn
        continue;
      }
      q[0] -= std::atan2(p.x(), p.z());
      q[1] += std::atan2(p.y(), p.z());
      q = q.cwiseMax(lo).cwiseMin(hi);
    }
  }
  q[0] += extra_yaw;
  q = q.cwiseMax(lo).cwiseMin(hi);
  Camera c;
  c.intrinsics = k;
  c.world_T_camera = world_T_body * head.forward(q);
  return c;
}
#else
    ;
#endif

/// @brief A solid of the scene.
struct Solid {
  /// @brief The shape of a solid.
  enum class Kind : std::uint8_t { Box, Cylinder, Ellipsoid, Capsule };
  Kind kind = Kind::Box;                             ///< its shape
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< capsule: one end
  Eigen::Vector3d half =
      Eigen::Vector3d::Zero();  ///< box: half sizes; cylinder: (r, r, h/2); ellipsoid: radii
  Eigen::Vector3d end = Eigen::Vector3d::Zero();  ///< capsule: the other end
  double radius = 0.0;                            ///< capsule
  Rgb color;                                      ///< its colour
  int object = -1;  ///< index of the scene object it belongs to, -1 for furniture and hands

  /// @brief The radius of a sphere about middle() that contains it (m).
  [[nodiscard]] double bound() const {
    return kind == Kind::Capsule ? 0.5 * (end - centre).norm() + radius : half.norm();
  }
  /// @brief Its centre (for a capsule: the middle of its axis).
  [[nodiscard]] Eigen::Vector3d middle() const {
    return kind == Kind::Capsule ? Eigen::Vector3d(0.5 * (centre + end)) : centre;
  }

  /// The first hit at t in (t_min, t_max) along o + t d (|d| = 1), or infinity; the normal at it.
  [[nodiscard]] double hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                           Eigen::Vector3d* normal) const {
    switch (kind) {
      case Kind::Box: return hit_box(o, d, t_min, normal);
      case Kind::Cylinder: return hit_cylinder(o, d, t_min, normal);
      case Kind::Ellipsoid: return hit_ellipsoid(o, d, t_min, normal);
      case Kind::Capsule: return hit_capsule(o, d, t_min, normal);
    }
    return std::numeric_limits<double>::infinity();
  }

 private:
  // The slab test; a camera inside a box sees nothing of it.
  double hit_box(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                 Eigen::Vector3d* normal) const {
    constexpr double inf = std::numeric_limits<double>::infinity();
    double t0 = -inf, t1 = inf;
    int axis0 = 0;
    for (int a = 0; a < 3; ++a) {
      const double lo = centre[a] - half[a] - o[a], hi = centre[a] + half[a] - o[a];
      if (std::abs(d[a]) < 1e-12) {
        if (lo > 0 || hi < 0) return inf;
        continue;
      }
      double ta = lo / d[a], tb = hi / d[a];
      if (ta > tb) std::swap(ta, tb);
      if (ta > t0) t0 = ta, axis0 = a;
      t1 = std::min(t1, tb);
    }
    if (t0 > t1 || t0 <= t_min) return inf;  // camera inside a box sees nothing of it
    if (normal) {
      normal->setZero();
      (*normal)[axis0] = d[axis0] > 0 ? -1.0 : 1.0;
    }
    return t0;
  }
  // The side (a quadratic in x, y) and the two caps.
  double hit_cylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                      Eigen::Vector3d* normal) const {
    constexpr double inf = std::numeric_limits<double>::infinity();
    const double r = half.x(), h = half.z();
    const Eigen::Vector3d p = o - centre;
    double best = inf;
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    const double a = d.x() * d.x() + d.y() * d.y();
    if (a > 1e-12) {
      const double b = p.x() * d.x() + p.y() * d.y(), c = p.x() * p.x() + p.y() * p.y() - r * r;
      const double disc = b * b - a * c;
      if (disc >= 0) {
        const double t = (-b - std::sqrt(disc)) / a;
        const double z = p.z() + t * d.z();
        if (t > t_min && std::abs(z) <= h)
          best = t, n = Eigen::Vector3d(p.x() + t * d.x(), p.y() + t * d.y(), 0).normalized();
      }
    }
    if (std::abs(d.z()) > 1e-12) {
      for (double cap : {h, -h}) {
        const double t = (cap - p.z()) / d.z();
        if (t > t_min && t < best) {
          const double x = p.x() + t * d.x(), y = p.y() + t * d.y();
          if (x * x + y * y <= r * r) best = t, n = Eigen::Vector3d(0, 0, cap > 0 ? 1.0 : -1.0);
        }
      }
    }
    if (normal && best < inf) *normal = n;
    return best;
  }
  // A unit sphere after scaling by the half-axes.
  double hit_ellipsoid(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                       Eigen::Vector3d* normal) const {
    constexpr double inf = std::numeric_limits<double>::infinity();
    const Eigen::Vector3d inv = half.cwiseInverse();
    const Eigen::Vector3d p = (o - centre).cwiseProduct(inv), q = d.cwiseProduct(inv);
    const double a = q.squaredNorm(), b = p.dot(q), c = p.squaredNorm() - 1.0;
    const double disc = b * b - a * c;
    if (disc < 0) return inf;
    const double t = (-b - std::sqrt(disc)) / a;
    if (t <= t_min) return inf;
    if (normal) *normal = (o + t * d - centre).cwiseProduct(inv).cwiseProduct(inv).normalized();
    return t;
  }
  // Inigo Quilez's capsule intersection.
  double hit_capsule(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                     Eigen::Vector3d* normal) const {
    constexpr double inf = std::numeric_limits<double>::infinity();
    const Eigen::Vector3d ba = end - centre, oa = o - centre;
    const double baba = ba.dot(ba), bard = ba.dot(d), baoa = ba.dot(oa), rdoa = d.dot(oa), oaoa = oa.dot(oa);
    const double r = radius;
    double a = baba - bard * bard, b = baba * rdoa - baoa * bard,
           c = baba * oaoa - baoa * baoa - r * r * baba;
    double h = b * b - a * c;
    double t = inf;
    if (h >= 0.0 && a > 1e-12) {
      t = (-b - std::sqrt(h)) / a;
      const double y = baoa + t * bard;
      if (!(y > 0.0 && y < baba)) {
        const Eigen::Vector3d oc = y <= 0.0 ? oa : Eigen::Vector3d(o - end);
        b = d.dot(oc), c = oc.dot(oc) - r * r, h = b * b - c;
        t = h > 0.0 ? -b - std::sqrt(h) : inf;
      }
    } else {
      for (const Eigen::Vector3d* e : {&centre, &end}) {
        const Eigen::Vector3d oc = o - *e;
        const double bb = d.dot(oc), cc = oc.dot(oc) - r * r, hh = bb * bb - cc;
        if (hh > 0.0) t = std::min(t, -bb - std::sqrt(hh));
      }
    }
    if (!(t > t_min)) return inf;
    if (normal) {
      const Eigen::Vector3d pa = o + t * d - centre;
      const double s = std::clamp(pa.dot(ba) / baba, 0.0, 1.0);
      *normal = (pa - s * ba).normalized();
    }
    return t;
  }
};

}  // namespace hifes::perception
