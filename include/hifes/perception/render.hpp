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

#include <hifes/detail/random.hpp>
#include <hifes/errors.hpp>
#include <hifes/perception/image.hpp>
#include <hifes/perception/scene.hpp>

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

/// @brief A rendered frame and the renderer's truth about it.
struct RenderedFrame {
  RgbdFrame frame;                          ///< the rendered colour and depth
  std::vector<std::size_t> visible_pixels;  ///< per scene object
  std::vector<std::int16_t> object_at;      ///< per pixel: the scene object seen there, or -1
};

/// @brief Options of the renderer.
struct RenderOptions {
  Intrinsics intrinsics = Intrinsics::from_fov(640, 480, 1.4);  ///< the camera model
  AeroView view;                                                ///< where Aero's head looks
  double look_away_yaw = -1.3;  ///< rad added to the neck yaw during a frame-out
  bool hands = true;            ///< draw the person's hands and arms
  double depth_noise = 0.001;   ///< m of Gaussian depth noise at 1 m, growing with z^2
  double color_noise = 2.0;     ///< 8-bit levels of Gaussian colour noise
  double near_clip = 0.15;      ///< nearest depth the sensor measures (m)
  double far_clip = 10.0;       ///< farthest depth it measures (m)
};

/// @brief Renders @p solids as seen by @p camera.
class Renderer {
 public:
  /// @brief A renderer with @p opt. @throws InvalidArgument if the options are out of range.
  explicit Renderer(const RenderOptions& opt = {}) : opt_(opt) {
    opt_.intrinsics.check();
    HIFES_REQUIRE(std::isfinite(opt_.depth_noise) && opt_.depth_noise >= 0 &&
                      std::isfinite(opt_.color_noise) && opt_.color_noise >= 0,
                  "render noise must be finite and >= 0");
    HIFES_REQUIRE(opt_.near_clip > 0 && opt_.far_clip > opt_.near_clip && opt_.far_clip <= 65.0,
                  "render clip range must be 0 < near < far <= 65 m");
  }

  /// @brief The options it renders with.
  [[nodiscard]] const RenderOptions& options() const noexcept { return opt_; }

  /// @brief Sets the solids that do not move (furniture): they are cast once per camera pose.
  void set_background(std::vector<Solid> solids) {
    background_ = std::move(solids);
    bg_valid_ = false;
  }

  /// @brief Renders the background and @p solids (first hits, Lambert shading, noise from
  /// @p seed); @p objects is the number of scene objects, for the visibility counts.
  [[nodiscard]] RenderedFrame render(const std::vector<Solid>& solids, const Camera& camera,
                                     std::size_t objects, std::uint64_t seed) {
    camera.check();
    const auto& K = camera.intrinsics;
    HIFES_REQUIRE(K.width == opt_.intrinsics.width && K.height == opt_.intrinsics.height,
                  "render: the camera's size differs from the renderer's");
    const int W = K.width, H = K.height;
    const std::size_t n = static_cast<std::size_t>(W) * static_cast<std::size_t>(H);
    const Eigen::Vector3d o = camera.world_T_camera.translation();
    const Eigen::Vector3d light = Eigen::Vector3d(-0.35, 0.25, 1.0).normalized();
    const auto same_k = [&](const Intrinsics& b) {
      return K.fx == b.fx && K.fy == b.fy && K.cx == b.cx && K.cy == b.cy;
    };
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
        Eigen::Vector3d nrm = Eigen::Vector3d::Zero();  // set by the hit cast() found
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
    ::hifes::detail::Rng rng(seed);
    for (std::size_t i = 0; i < n; ++i) {
      if (sid_[i] == -1) continue;
      const double z = tbest_[i] * zfac_[i];
      if (z < opt_.near_clip || z > opt_.far_clip) continue;
      const Solid& sol = sid_[i] >= 0 ? solids[static_cast<std::size_t>(sid_[i])]
                                      : background_[static_cast<std::size_t>(-2 - sid_[i])];
      double shade = bg_shade_[i];
      if (sid_[i] >= 0) {
        Eigen::Vector3d nrm = Eigen::Vector3d::Zero();  // set by the hit cast() found
        (void)sol.hit(o, dirs_[i], 0.0, &nrm);
        if (nrm.dot(dirs_[i]) > 0) nrm = -nrm;  // inside faces (an open box) face the camera
        shade = 0.45 + 0.55 * std::max(0.0, nrm.dot(light));
      }
      const auto channel = [&](std::uint8_t c) {
        const double x = c * shade + (opt_.color_noise > 0 ? opt_.color_noise * gauss(rng) : 0.0);
        return static_cast<std::uint8_t>(std::clamp(round_half_away(std::clamp(x, -1.0, 256.0)), 0LL, 255LL));
      };
      out.frame.color.data[i] = Rgb{channel(sol.color.r), channel(sol.color.g), channel(sol.color.b)};
      const double zn = opt_.depth_noise > 0 ? z + opt_.depth_noise * z * z * gauss(rng) : z;
      const double mm = std::max(zn, opt_.near_clip) * 1000.0;  // > 0
      const double mm_round = mm < 1e15 ? static_cast<double>(round_half_away(mm)) : std::round(mm);
      out.frame.depth.data[i] = static_cast<float>(mm_round / 1000.0);  // millimetres
      if (sol.object >= 0 && static_cast<std::size_t>(sol.object) < objects) {
        out.object_at[i] = static_cast<std::int16_t>(sol.object);
        ++out.visible_pixels[static_cast<std::size_t>(sol.object)];
      }
    }
    return out;
  }

 private:
  /// First hits of @p solids into t / sid (solid s is stored as base + s, or -2 - s when base < 0).
  void cast(const std::vector<Solid>& solids, const Camera& camera, int base, std::vector<double>& t,
            std::vector<int>& sid) const {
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
          const std::size_t i =
              static_cast<std::size_t>(v) * static_cast<std::size_t>(W) + static_cast<std::size_t>(u);
          const double h = sol.hit(o, dirs_[i], 0.0, nullptr);
          if (h < t[i]) t[i] = h, sid[i] = id;
        }
    }
  }

  /// std::llround(@p x) for |x| < 2^52 (the caller keeps it so): the truncation, then half away
  /// from zero (x minus its truncation is exact). The four values of a pixel (three channels,
  /// the depth) went through libm's lround() and round(): a tenth of render()'s time.
  static long long round_half_away(double x) noexcept {
    const auto t = static_cast<long long>(x);
    const double f = x - static_cast<double>(t);
    // Without branches: which way a pixel rounds is a coin toss, and a mispredicted branch for
    // each of the four values made render() twice as slow as the libm calls.
    return t + static_cast<long long>(f >= 0.5) - static_cast<long long>(f <= -0.5);
  }

  /// An approximately Gaussian number (sum of four uniforms, unit variance): cheap and portable.
  static double gauss(::hifes::detail::Rng& rng) {
    const std::uint64_t x = rng.next();
    const double s = static_cast<double>(x & 0xffff) + static_cast<double>((x >> 16) & 0xffff) +
                     static_cast<double>((x >> 32) & 0xffff) + static_cast<double>(x >> 48);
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

}  // namespace hifes::perception
