// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief A ray-casting renderer of tidying scenes for tests and demos: the generator's scripts
/// drawn as RGB-D frames from Aero's head camera, with real occlusion.
///
/// Solids: a dish is a flat closed cylinder; a box is open at the top (five walls of 6 mm),
/// upside down once turned over something; a toy is an ellipsoid; a cup is a closed cylinder
/// (its opening is not drawn, so what is in it is hidden, as in the generator); the table and
/// the shelf are slabs from their place regions; a wall and a floor close the background. The
/// person's hands and arms are skin-coloured spheres and capsules: a hand comes in from its rest
/// beyond the table before each action, holds the top of the moved object while it moves, and
/// goes back after. Depth is the z of the first hit along each pixel's ray; colour is the
/// surface colour times a Lambert factor in [0.45, 1] (so hue and saturation stay the
/// object's), plus optional noise. The renderer also counts each object's visible pixels: the
/// truth that the tracker is tested against.
///
/// Camera: aero_camera() puts the optical frame where Aero's head chain puts it
/// (aero_head_camera()) for a body_link pose and neck angles; by default the robot stands back
/// from the table with its lifter lowered and looks between the table and the shelf
/// (docs/perception.md). While the script's tracker model has a frame-out, the neck yaws away.

#include <hifes/motion/aero.hpp>
#include <hifes/errors.hpp>
#include <hifes/perception/image.hpp>
#include <hifes/perception/tracker.hpp>
#include <hifes/sim/demonstration.hpp>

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
  double neck_y = 0.0, neck_p = 0.0, neck_r = 0.0;  ///< rad, used when look_at is not set
};

/// @brief The camera of Aero's head for @p view, with @p extra_yaw added to the neck yaw (to look
/// away). Neck angles are clamped to their limits. @throws InvalidArgument on a non-finite view.
[[nodiscard]] inline Camera aero_camera(const AeroView& view, const Intrinsics& k, double extra_yaw = 0.0) {
  HIFES_REQUIRE(view.body.allFinite() && std::isfinite(view.neck_y) && std::isfinite(view.neck_p) && std::isfinite(view.neck_r) &&
                    std::isfinite(extra_yaw) && (!view.look_at || view.look_at->allFinite()),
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

/// @brief A solid of the scene.
struct Solid {
  enum class Kind : std::uint8_t { Box, Cylinder, Ellipsoid, Capsule };
  Kind kind = Kind::Box;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< capsule: one end
  Eigen::Vector3d half = Eigen::Vector3d::Zero();    ///< box: half sizes; cylinder: (r, r, h/2); ellipsoid: radii
  Eigen::Vector3d end = Eigen::Vector3d::Zero();     ///< capsule: the other end
  double radius = 0.0;                               ///< capsule
  Rgb color;
  int object = -1;  ///< index of the scene object it belongs to, -1 for furniture and hands

  [[nodiscard]] double bound() const {
    return kind == Kind::Capsule ? 0.5 * (end - centre).norm() + radius : half.norm();
  }
  [[nodiscard]] Eigen::Vector3d middle() const { return kind == Kind::Capsule ? Eigen::Vector3d(0.5 * (centre + end)) : centre; }

  /// The first hit at t in (t_min, t_max) along o + t d (|d| = 1), or infinity; the normal at it.
  [[nodiscard]] double hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min, Eigen::Vector3d* normal) const {
    constexpr double inf = std::numeric_limits<double>::infinity();
    switch (kind) {
      case Kind::Box: {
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
      case Kind::Cylinder: {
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
            if (t > t_min && std::abs(z) <= h) best = t, n = Eigen::Vector3d(p.x() + t * d.x(), p.y() + t * d.y(), 0).normalized();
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
      case Kind::Ellipsoid: {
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
      case Kind::Capsule: {
        // Inigo Quilez's capsule intersection.
        const Eigen::Vector3d ba = end - centre, oa = o - centre;
        const double baba = ba.dot(ba), bard = ba.dot(d), baoa = ba.dot(oa), rdoa = d.dot(oa), oaoa = oa.dot(oa);
        const double r = radius;
        double a = baba - bard * bard, b = baba * rdoa - baoa * bard, c = baba * oaoa - baoa * baoa - r * r * baba;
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
    }
    return inf;
  }
};

/// @brief A rendered frame and the renderer's truth about it.
struct RenderedFrame {
  RgbdFrame frame;
  std::vector<std::size_t> visible_pixels;  ///< per scene object
  std::vector<std::int16_t> object_at;      ///< per pixel: the scene object seen there, or -1
};

/// @brief Options of the renderer.
struct RenderOptions {
  Intrinsics intrinsics = Intrinsics::from_fov(640, 480, 1.4);
  AeroView view;
  double look_away_yaw = -1.3;  ///< rad added to the neck yaw during a frame-out
  bool hands = true;            ///< draw the person's hands and arms
  double depth_noise = 0.001;   ///< m of Gaussian depth noise at 1 m, growing with z^2
  double color_noise = 2.0;     ///< 8-bit levels of Gaussian colour noise
  double near_clip = 0.15, far_clip = 10.0;  ///< m, as the camera's sensor
};

/// @brief Renders @p solids as seen by @p camera.
class Renderer {
 public:
  explicit Renderer(const RenderOptions& opt = {}) : opt_(opt) {
    opt_.intrinsics.check();
    HIFES_REQUIRE(std::isfinite(opt_.depth_noise) && opt_.depth_noise >= 0 && std::isfinite(opt_.color_noise) && opt_.color_noise >= 0,
                  "render noise must be finite and >= 0");
    HIFES_REQUIRE(opt_.near_clip > 0 && opt_.far_clip > opt_.near_clip && opt_.far_clip <= 65.0, "render clip range must be 0 < near < far <= 65 m");
  }

  [[nodiscard]] const RenderOptions& options() const noexcept { return opt_; }

  /// @brief Sets the solids that do not move (furniture): they are cast once per camera pose.
  void set_background(std::vector<Solid> solids) {
    background_ = std::move(solids);
    bg_valid_ = false;
  }

  /// @brief Renders the background and @p solids (first hits, Lambert shading, noise from
  /// @p seed); @p objects is the number of scene objects, for the visibility counts.
  [[nodiscard]] RenderedFrame render(const std::vector<Solid>& solids, const Camera& camera, std::size_t objects, std::uint64_t seed) {
    camera.check();
    const auto& K = camera.intrinsics;
    HIFES_REQUIRE(K.width == opt_.intrinsics.width && K.height == opt_.intrinsics.height, "render: the camera's size differs from the renderer's");
    const int W = K.width, H = K.height;
    const std::size_t n = static_cast<std::size_t>(W) * static_cast<std::size_t>(H);
    const Eigen::Vector3d o = camera.world_T_camera.translation();
    const Eigen::Vector3d light = Eigen::Vector3d(-0.35, 0.25, 1.0).normalized();
    const auto same_k = [&](const Intrinsics& b) { return K.fx == b.fx && K.fy == b.fy && K.cx == b.cx && K.cy == b.cy; };
    if (!bg_valid_ || !(camera.world_T_camera.matrix() == bg_pose_.matrix()) || !same_k(bg_k_)) {
      const Eigen::Matrix3d R = camera.world_T_camera.linear();
      dirs_.resize(n);
      zfac_.resize(n);
      for (int v = 0; v < H; ++v)
        for (int u = 0; u < W; ++u) {
          const Eigen::Vector3d dc((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);
          const double len = dc.norm();
          dirs_[static_cast<std::size_t>(v * W + u)] = R * (dc / len);
          zfac_[static_cast<std::size_t>(v * W + u)] = 1.0 / len;
        }
      bg_t_.assign(n, std::numeric_limits<double>::infinity());
      bg_sid_.assign(n, -1);
      bg_shade_.assign(n, 0.0);
      cast(background_, camera, -2, bg_t_, bg_sid_);
      for (std::size_t i = 0; i < n; ++i) {
        if (bg_sid_[i] == -1) continue;
        Eigen::Vector3d nrm;
        (void)background_[static_cast<std::size_t>(-2 - bg_sid_[i])].hit(o, dirs_[i], 0.0, &nrm);
        if (nrm.dot(dirs_[i]) > 0) nrm = -nrm;
        bg_shade_[i] = 0.45 + 0.55 * std::max(0.0, nrm.dot(light));
      }
      bg_pose_ = camera.world_T_camera;
      bg_k_ = camera.intrinsics;
      bg_valid_ = true;
    }
    tbest_ = bg_t_;
    sid_ = bg_sid_;
    cast(solids, camera, 0, tbest_, sid_);
    RenderedFrame out;
    out.frame.camera = camera;
    out.frame.color = ColorImage(W, H);
    out.frame.depth = DepthImage(W, H);
    out.visible_pixels.assign(objects, 0);
    out.object_at.assign(n, -1);
    sim::detail::Rng rng(seed);
    for (std::size_t i = 0; i < n; ++i) {
      if (sid_[i] == -1) continue;
      const double z = tbest_[i] * zfac_[i];
      if (z < opt_.near_clip || z > opt_.far_clip) continue;
      const Solid& sol = sid_[i] >= 0 ? solids[static_cast<std::size_t>(sid_[i])] : background_[static_cast<std::size_t>(-2 - sid_[i])];
      double shade = bg_shade_[i];
      if (sid_[i] >= 0) {
        Eigen::Vector3d nrm;
        (void)sol.hit(o, dirs_[i], 0.0, &nrm);
        if (nrm.dot(dirs_[i]) > 0) nrm = -nrm;  // inside faces (an open box) face the camera
        shade = 0.45 + 0.55 * std::max(0.0, nrm.dot(light));
      }
      const auto channel = [&](std::uint8_t c) {
        const double x = c * shade + (opt_.color_noise > 0 ? opt_.color_noise * gauss(rng) : 0.0);
        return static_cast<std::uint8_t>(std::clamp(std::lround(x), 0L, 255L));
      };
      out.frame.color.data[i] = Rgb{channel(sol.color.r), channel(sol.color.g), channel(sol.color.b)};
      const double zn = opt_.depth_noise > 0 ? z + opt_.depth_noise * z * z * gauss(rng) : z;
      out.frame.depth.data[i] = static_cast<float>(std::round(std::max(zn, opt_.near_clip) * 1000.0) / 1000.0);  // millimetres
      if (sol.object >= 0 && static_cast<std::size_t>(sol.object) < objects) {
        out.object_at[i] = static_cast<std::int16_t>(sol.object);
        ++out.visible_pixels[static_cast<std::size_t>(sol.object)];
      }
    }
    return out;
  }

 private:
  /// First hits of @p solids into t / sid (solid s is stored as base + s, or -2 - s when base < 0).
  void cast(const std::vector<Solid>& solids, const Camera& camera, int base, std::vector<double>& t, std::vector<int>& sid) const {
    const auto& K = camera.intrinsics;
    const int W = K.width, H = K.height;
    const Eigen::Vector3d o = camera.world_T_camera.translation();
    const Eigen::Isometry3d camera_T_world = camera.world_T_camera.inverse();
    for (std::size_t s = 0; s < solids.size(); ++s) {
      const Solid& sol = solids[s];
      // Screen rectangle of the bounding sphere (the whole image when it reaches the camera plane).
      int u0 = 0, v0 = 0, u1 = W - 1, v1 = H - 1;
      const Eigen::Vector3d c = camera_T_world * sol.middle();
      const double rad = sol.bound();
      if (c.z() - rad > opt_.far_clip || c.z() + rad < 0.0) continue;
      if (c.z() - rad > 0.05) {
        const double zc = c.z() - rad;
        const double ex = rad * K.fx / zc + 2, ey = rad * K.fy / zc + 2;
        const Eigen::Vector2d px = K.project(c);
        u0 = std::max(0, static_cast<int>(std::floor(std::max(-1e6, px.x() - ex))));
        u1 = std::min(W - 1, static_cast<int>(std::ceil(std::min(1e6, px.x() + ex))));
        v0 = std::max(0, static_cast<int>(std::floor(std::max(-1e6, px.y() - ey))));
        v1 = std::min(H - 1, static_cast<int>(std::ceil(std::min(1e6, px.y() + ey))));
      }
      const int id = base < 0 ? -2 - static_cast<int>(s) : base + static_cast<int>(s);
      for (int v = v0; v <= v1; ++v)
        for (int u = u0; u <= u1; ++u) {
          const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(W) + static_cast<std::size_t>(u);
          const double h = sol.hit(o, dirs_[i], 0.0, nullptr);
          if (h < t[i]) t[i] = h, sid[i] = id;
        }
    }
  }

  /// An approximately Gaussian number (sum of four uniforms, unit variance): cheap and portable.
  static double gauss(sim::detail::Rng& rng) {
    const std::uint64_t x = rng.next();
    const double s = static_cast<double>(x & 0xffff) + static_cast<double>((x >> 16) & 0xffff) + static_cast<double>((x >> 32) & 0xffff) +
                     static_cast<double>(x >> 48);
    return (s / 65536.0 - 2.0) * 1.7320508075688772;
  }

  RenderOptions opt_;
  std::vector<Solid> background_;
  bool bg_valid_ = false;
  Eigen::Isometry3d bg_pose_ = Eigen::Isometry3d::Identity();
  Intrinsics bg_k_;
  std::vector<Eigen::Vector3d> dirs_;
  std::vector<double> zfac_, tbest_, bg_t_, bg_shade_;
  std::vector<int> sid_, bg_sid_;
};

namespace detail {
struct NamedColor {
  const char* word;
  Rgb rgb;
};
inline constexpr NamedColor palette[] = {{"red", {220, 30, 30}},   {"orange", {240, 140, 20}}, {"yellow", {230, 210, 30}}, {"green", {40, 170, 60}},
                                         {"cyan", {30, 190, 200}}, {"blue", {40, 80, 220}},    {"purple", {140, 50, 200}}, {"pink", {230, 60, 160}}};
/// Each name's palette index: its first colour word, else the first one no other object uses
/// (-1 when none is left).
inline std::vector<int> palette_indices(const std::vector<std::string>& names) {
  std::vector<int> which(names.size(), -1);
  for (std::size_t k = 0; k < names.size(); ++k) {
    std::size_t best = std::string::npos;
    for (int p = 0; p < 8; ++p) {
      const auto at = names[k].find(palette[p].word);
      if (at != std::string::npos && at < best) best = at, which[k] = p;  // the first colour word
    }
  }
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (which[k] >= 0) continue;
    for (int p = 0; p < 8 && which[k] < 0; ++p)
      if (std::find(which.begin(), which.end(), p) == which.end()) which[k] = p;
  }
  return which;
}
}  // namespace detail

/// @brief Why the renderer cannot colour @p names so that the tracker tells them apart: the
/// index of the object concerned and the message, or nullopt when it can (object_colors()).
[[nodiscard]] inline std::optional<std::pair<std::size_t, std::string>> color_fault(const std::vector<std::string>& names) {
  const auto which = detail::palette_indices(names);
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (which[k] < 0) return std::make_pair(k, "expected at most 8 objects without a colour word the tracker could tell apart, found '" + names[k] + "' beyond them");
    for (std::size_t j = 0; j < k; ++j)
      if (which[k] == which[j])
        return std::make_pair(k, "expected objects of distinct colours, found '" + names[j] + "' and '" + names[k] + "' of the same colour (" +
                                     detail::palette[which[k]].word + "): the tracker could not tell them apart");
  }
  return std::nullopt;
}

/// @brief The colour the renderer gives an object: from a colour word in its name (red, orange,
/// yellow, green, cyan, blue, purple, pink), else the first palette colour no other object uses.
/// @throws InvalidArgument with color_fault()'s message when two objects would share a colour.
[[nodiscard]] inline std::vector<Rgb> object_colors(const std::vector<std::string>& names) {
  if (const auto fault = color_fault(names)) ::hifes::detail::fail_precondition("object_colors", fault->second);
  std::vector<Rgb> out;
  for (int w : detail::palette_indices(names)) out.push_back(detail::palette[w].rgb);
  return out;
}

/// @brief The person's skin, drawn for hands and arms.
inline constexpr Rgb skin_color{225, 175, 150};

/// @brief The tracker's model of an object the renderer draws in @p rgb: hue within 12 degrees,
/// saturation at least 0.55 (skin and furniture stay below), value at least 0.2; the size gate
/// from the object's shape (see docs/perception.md).
[[nodiscard]] inline ObjectModel model_for(const sim::SimObject& o, Rgb rgb) {
  float h, s, v;
  rgb_to_hsv(rgb, h, s, v);
  ObjectModel m;
  m.name = o.name;
  const double hue = std::round(static_cast<double>(h));
  m.color.hue_min = std::fmod(hue + 360.0 - 12.0, 360.0);
  m.color.hue_max = std::fmod(hue + 12.0, 360.0);
  m.color.sat_min = 0.55;
  m.color.val_min = 0.2;
  const double r = o.radius, ht = o.height;
  const double largest = std::max(2.0 * r, ht);
  m.size.min_points = 15;
  m.size.max_extent = 1.25 * largest + 0.03;  // its bounding box, with room for depth noise
  switch (o.shape) {
    case sim::Shape::Dish:
      // at least a quarter of its disc: the rim of a dish under another is not a dish
      m.size.min_area = 0.25 * 3.141592653589793 * r * r;
      m.size.min_extent = 0.5 * largest;
      break;
    case sim::Shape::Box:
    case sim::Shape::Cup:
      m.size.min_area = 0.25 * 2.0 * r * ht;
      m.size.min_extent = 0.4 * largest;
      break;
    case sim::Shape::Toy:
      // most of its height: the top of a toy inside a box is not the toy
      m.size.min_area = 0.3 * 3.141592653589793 * r * 0.5 * ht;
      m.size.min_extent = 0.7 * largest;
      break;
  }
  const auto mm = [](double x) { return std::round(x * 1e4) / 1e4; };  // files stay readable
  m.size.min_extent = mm(m.size.min_extent), m.size.max_extent = mm(m.size.max_extent), m.size.min_area = mm(m.size.min_area);
  return m;
}

/// @brief Renders a generated demonstration frame by frame: the script gives the solids and the
/// hands, the demonstration's truth the positions at each frame.
class DemoRenderer {
 public:
  /// @throws InvalidArgument when @p demo was not generated from @p script (object count), or
  /// on bad options or colours.
  DemoRenderer(sim::Script script, sim::Demonstration demo, RenderOptions opt = {})
      : script_(std::move(script)), demo_(std::move(demo)), renderer_(opt), opt_(opt) {
    HIFES_REQUIRE(demo_.truth.position.size() == script_.objects.size() && demo_.truth.inverted.size() == script_.objects.size(),
                  "the demonstration was not generated from this script");
    std::vector<std::string> names;
    for (const auto& o : script_.objects) names.push_back(o.name);
    colors_ = object_colors(names);
    camera_ = aero_camera(opt.view, opt.intrinsics);
    away_ = aero_camera(opt.view, opt.intrinsics, opt.look_away_yaw);
    plan_hands();
    renderer_.set_background(background());
  }

  [[nodiscard]] std::size_t frames() const noexcept { return demo_.track.frame_count(); }
  [[nodiscard]] const Camera& camera() const noexcept { return camera_; }
  /// @brief The tracker models of the script's objects, matching the colours drawn.
  [[nodiscard]] std::vector<ObjectModel> models() const {
    std::vector<ObjectModel> m;
    for (std::size_t k = 0; k < script_.objects.size(); ++k) m.push_back(model_for(script_.objects[k], colors_[k]));
    return m;
  }
  [[nodiscard]] const std::vector<Rgb>& colors() const noexcept { return colors_; }

  /// @brief The camera of frame @p f (turned away during a frame-out).
  [[nodiscard]] const Camera& camera_at(std::size_t f) const {
    const double t = demo_.track.time(f);
    for (const auto& [a, b] : script_.tracker.frame_outs)
      if (t >= a && t < b) return away_;
    return camera_;
  }

  /// @brief The solids that move in frame @p f (objects and hands; the furniture is background()).
  [[nodiscard]] std::vector<Solid> solids(std::size_t f) const {
    HIFES_REQUIRE(f < frames(), "frame " + std::to_string(f) + " is beyond the demonstration's " + std::to_string(frames()));
    std::vector<Solid> s;
    const auto& truth = demo_.truth;
    for (std::size_t k = 0; k < script_.objects.size(); ++k) {
      const auto& o = script_.objects[k];
      const Eigen::Vector3d p = truth.position[k][f];
      Solid x;
      x.color = colors_[k];
      x.object = static_cast<int>(k);
      x.centre = p;
      switch (o.shape) {
        case sim::Shape::Dish:
        case sim::Shape::Cup:
          x.kind = Solid::Kind::Cylinder;
          x.half = Eigen::Vector3d(o.radius, o.radius, 0.5 * o.height);
          s.push_back(x);
          break;
        case sim::Shape::Toy:
          x.kind = Solid::Kind::Ellipsoid;
          x.half = Eigen::Vector3d(o.radius, o.radius, 0.5 * o.height);
          s.push_back(x);
          break;
        case sim::Shape::Box: {
          const double r = o.radius, h = 0.5 * o.height, w = 0.003;
          const double floor_z = truth.inverted[k][f] ? h - w : -h + w;  // upside down: the floor is on top
          x.kind = Solid::Kind::Box;
          x.centre = p + Eigen::Vector3d(0, 0, floor_z), x.half = Eigen::Vector3d(r, r, w);
          s.push_back(x);
          x.centre = p + Eigen::Vector3d(r - w, 0, 0), x.half = Eigen::Vector3d(w, r, h);
          s.push_back(x);
          x.centre = p + Eigen::Vector3d(-r + w, 0, 0);
          s.push_back(x);
          x.centre = p + Eigen::Vector3d(0, r - w, 0), x.half = Eigen::Vector3d(r, w, h);
          s.push_back(x);
          x.centre = p + Eigen::Vector3d(0, -r + w, 0);
          s.push_back(x);
          break;
        }
      }
    }
    if (opt_.hands) {
      for (const auto& hand : hands_) {
        const Eigen::Vector3d at = hand_position(hand, f);
        Solid palm;
        palm.kind = Solid::Kind::Capsule;
        palm.centre = palm.end = at;
        palm.radius = 0.045;
        palm.color = skin_color;
        s.push_back(palm);
        Solid arm = palm;
        arm.centre = at + Eigen::Vector3d(0.02, 0, 0.03);
        arm.end = hand.shoulder;
        arm.radius = 0.035;
        s.push_back(arm);
      }
    }
    return s;
  }

  /// @brief The furniture: place boards (a shelf gets a back panel), the floor and a wall.
  [[nodiscard]] std::vector<Solid> background() const {
    std::vector<Solid> s;
    const auto slab = [&](Eigen::Vector3d lo, Eigen::Vector3d hi, Rgb c) {
      Solid x;
      x.kind = Solid::Kind::Box;
      x.centre = 0.5 * (lo + hi), x.half = 0.5 * (hi - lo), x.color = c;
      s.push_back(x);
    };
    for (const auto& p : script_.places) {
      // a place region holds what rests on a board at its lower face plus 5 cm
      const double top = p.min.z() + 0.05;
      const bool shelf = p.name.find("shelf") != std::string::npos;
      slab(Eigen::Vector3d(p.min.x(), p.min.y(), top - 0.03), Eigen::Vector3d(p.max.x(), p.max.y(), top),
           shelf ? Rgb{205, 195, 180} : Rgb{175, 170, 165});
      if (shelf) slab(Eigen::Vector3d(p.min.x(), p.max.y(), top), Eigen::Vector3d(p.max.x(), p.max.y() + 0.02, top + 0.45), Rgb{205, 195, 180});
    }
    slab(Eigen::Vector3d(-5, -5, -0.02), Eigen::Vector3d(5, 5, 0.0), Rgb{90, 90, 95});       // floor
    slab(Eigen::Vector3d(2.2, -5, 0.0), Eigen::Vector3d(2.25, 5, 3.0), Rgb{125, 128, 132});  // wall behind the person
    return s;
  }


  /// @brief Renders frame @p f; the noise comes from @p seed and the frame index.
  [[nodiscard]] RenderedFrame render(std::size_t f, std::uint64_t seed = 1) {
    auto r = renderer_.render(solids(f), camera_at(f), script_.objects.size(), seed * 0x9E3779B97F4A7C15ULL + f);
    r.frame.time = demo_.track.time(f);
    return r;
  }

 private:
  struct HandUse {
    std::size_t object;
    double start, end;
  };
  struct Hand {
    Eigen::Vector3d rest, shoulder;
    std::vector<HandUse> uses;
  };
  static constexpr double reach_s = 0.8;  // s to come in from rest, and to go back

  void plan_hands() {
    // Two hands, the person across the table (x beyond the places), resting beyond the table.
    double far_x = 1.0, mid_y = 0.0, top = 0.7;
    if (!script_.places.empty()) {
      far_x = -1e9;
      for (const auto& p : script_.places) far_x = std::max(far_x, p.max.x()), top = std::max(top, p.min.z() + 0.05);
      mid_y = 0.5 * (script_.places.front().min.y() + script_.places.front().max.y());
    }
    hands_.resize(2);
    for (std::size_t i = 0; i < 2; ++i) {
      const double side = i == 0 ? -0.25 : 0.25;
      hands_[i].rest = Eigen::Vector3d(far_x + 0.30, mid_y + side, top + 0.15);
      hands_[i].shoulder = Eigen::Vector3d(far_x + 0.50, mid_y + 1.4 * side, top + 0.55);
    }
    std::vector<std::size_t> order(script_.actions.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return script_.actions[a].start < script_.actions[b].start; });
    for (std::size_t i : order) {
      const auto& a = script_.actions[i];
      std::size_t k = 0;
      const std::string want = canonical_name(a.object);
      for (; k < script_.objects.size(); ++k)
        if (canonical_name(script_.objects[k].name) == want) break;
      if (k == script_.objects.size()) continue;  // generate() refuses such a script
      const HandUse use{k, a.start, a.start + a.duration};
      // the hand on the object's side, else the one free the longest
      const double y = demo_.truth.position[k].empty() ? 0.0 : demo_.truth.position[k].front().y();
      std::size_t pick = y >= mid_y ? 1 : 0;
      const auto free_at = [&](const Hand& h) { return h.uses.empty() ? -1e9 : h.uses.back().end + 2 * reach_s; };
      if (free_at(hands_[pick]) > use.start) pick = 1 - pick;
      if (free_at(hands_[pick]) > use.start) pick = free_at(hands_[0]) <= free_at(hands_[1]) ? 0 : 1;
      hands_[pick].uses.push_back(use);
    }
  }

  /// Where a hand is in frame f: on the moved object, on its way, or at rest.
  Eigen::Vector3d hand_position(const Hand& h, std::size_t f) const {
    const double t = demo_.track.time(f);
    const auto grip = [&](std::size_t k) {
      const auto& o = script_.objects[k];
      return Eigen::Vector3d(demo_.truth.position[k][f] + Eigen::Vector3d(0, 0, 0.5 * o.height + 0.04));
    };
    const auto ease = [](double x) { return sim::detail::smoothstep(x); };
    for (const auto& u : h.uses) {
      if (t >= u.start - reach_s && t < u.start) return Eigen::Vector3d(h.rest + ease((t - (u.start - reach_s)) / reach_s) * (grip(u.object) - h.rest));
      if (t >= u.start && t <= u.end) return grip(u.object);
      if (t > u.end && t <= u.end + reach_s) return Eigen::Vector3d(grip(u.object) + ease((t - u.end) / reach_s) * (h.rest - grip(u.object)));
    }
    return h.rest;
  }

  sim::Script script_;
  sim::Demonstration demo_;  // its own copy: a temporary demonstration may be passed
  Renderer renderer_;
  RenderOptions opt_;
  std::vector<Rgb> colors_;
  Camera camera_, away_;
  std::vector<Hand> hands_;
};

}  // namespace hifes::perception
