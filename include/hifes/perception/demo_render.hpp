// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief A generated demonstration drawn frame by frame (DemoRenderer), and written as a frame
/// directory the tracker reads (render_demonstration(), `hifes render`).

#include <hifes/detail/extern_template.hpp>
#include <hifes/detail/random.hpp>
#include <hifes/errors.hpp>
#include <hifes/input.hpp>
#include <hifes/perception/colors.hpp>
#include <hifes/perception/frame_dir.hpp>
#include <hifes/perception/render.hpp>
#include <hifes/perception/scene.hpp>
#include <hifes/sim/demonstration.hpp>
#include <hifes/track/names.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

namespace hifes::perception {

/// @brief Renders a generated demonstration frame by frame: the script gives the solids and the
/// hands, the demonstration's truth the positions at each frame.
class DemoRenderer {
 public:
  /// @throws InvalidArgument when @p demo was not generated from @p script (object count), or
  /// on bad options or colours.
  DemoRenderer(sim::Script script, sim::Demonstration demo, RenderOptions opt = {})
      : script_(std::move(script)), demo_(std::move(demo)), renderer_(opt), opt_(opt) {
    HIFES_REQUIRE(demo_.truth.position.size() == script_.objects.size() &&
                      demo_.truth.inverted.size() == script_.objects.size(),
                  "the demonstration was not generated from this script");
    std::vector<std::string> names;
    for (const auto& o : script_.objects) names.push_back(o.name);
    colors_ = object_colors(names);
    camera_ = aero_camera(opt.view, opt.intrinsics);
    away_ = aero_camera(opt.view, opt.intrinsics, opt.look_away_yaw);
    plan_hands();
    renderer_.set_background(background());
  }

  /// @brief The number of frames of the demonstration.
  [[nodiscard]] std::size_t frames() const noexcept { return demo_.track.frame_count(); }
  /// @brief The head camera (its pose at the first frame).
  [[nodiscard]] const Camera& camera() const noexcept { return camera_; }
  /// @brief The tracker models of the script's objects, matching the colours drawn.
  [[nodiscard]] std::vector<ObjectModel> models() const {
    std::vector<ObjectModel> m;
    for (std::size_t k = 0; k < script_.objects.size(); ++k)
      m.push_back(model_for(script_.objects[k], colors_[k]));
    return m;
  }
  /// @brief The colour of each object, in the demonstration's object order.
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
    HIFES_REQUIRE(f < frames(), "frame " + std::to_string(f) + " is beyond the demonstration's " +
                                    std::to_string(frames()));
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
      if (shelf)
        slab(Eigen::Vector3d(p.min.x(), p.max.y(), top),
             Eigen::Vector3d(p.max.x(), p.max.y() + 0.02, top + 0.45), Rgb{205, 195, 180});
    }
    slab(Eigen::Vector3d(-5, -5, -0.02), Eigen::Vector3d(5, 5, 0.0), Rgb{90, 90, 95});  // floor
    slab(Eigen::Vector3d(2.2, -5, 0.0), Eigen::Vector3d(2.25, 5, 3.0),
         Rgb{125, 128, 132});  // wall behind the person
    return s;
  }

  /// @brief Renders frame @p f; the noise comes from @p seed and the frame index.
  [[nodiscard]] RenderedFrame render(std::size_t f, std::uint64_t seed = 1) {
    auto r =
        renderer_.render(solids(f), camera_at(f), script_.objects.size(), seed * 0x9E3779B97F4A7C15ULL + f);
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
      for (const auto& p : script_.places)
        far_x = std::max(far_x, p.max.x()), top = std::max(top, p.min.z() + 0.05);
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
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return script_.actions[a].start < script_.actions[b].start;
    });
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
      const auto free_at = [&](const Hand& h) {
        return h.uses.empty() ? -1e9 : h.uses.back().end + 2 * reach_s;
      };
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
      if (t >= u.start - reach_s && t < u.start)
        return Eigen::Vector3d(h.rest +
                               ease((t - (u.start - reach_s)) / reach_s) * (grip(u.object) - h.rest));
      if (t >= u.start && t <= u.end) return grip(u.object);
      if (t > u.end && t <= u.end + reach_s)
        return Eigen::Vector3d(grip(u.object) + ease((t - u.end) / reach_s) * (h.rest - grip(u.object)));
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

/// @brief The most pixels render_demonstration() writes, frames x width x height (1.25 GiB of
/// images, about a minute of rendering).
inline constexpr std::size_t render_max_pixels = std::size_t{1} << 28;
/// @brief The most pixels of one rendered frame (2048 x 2048: the renderer holds about 64 bytes
/// a pixel, so under 400 MiB).
inline constexpr std::size_t render_max_frame_pixels = std::size_t{1} << 22;

/// @brief Generates @p script with @p seed, draws every frame with @p opt and writes them to
/// the directory @p dir (made with its parents) as a frame directory the tracker reads
/// (write_frame(), write_frame_directory()), with `truth.txt` holding the truth's goals and
/// usages (sim::write_truth()). The tracker's misses then come from the pixels alone, so the
/// script's drop-out rate is not applied. @p source names the script in messages.
/// @return the number of frames written.
/// @throws ParseError at the `object` line of the second of two objects the renderer cannot
///         tell apart by colour (color_fault()); LimitError beyond render_max_pixels or
///         render_max_frame_pixels; InvalidArgument naming the path when it cannot be written.
HIFES_INLINE std::size_t render_demonstration(const std::string& dir, sim::Script script, std::uint64_t seed,
                                              const RenderOptions& opt = {},
                                              const std::string& source = "<script>")
#if HIFES_BODIES
{
  script.tracker.dropout = 0.0;
  std::vector<std::string> names;
  for (const auto& o : script.objects) names.push_back(canonical_name(o.name));
  if (const auto fault = color_fault(names))
    ::hifes::detail::fail_parse(source, script.objects[fault->first].line, 0, fault->second);
  const auto w = static_cast<std::size_t>(opt.intrinsics.width),
             h = static_cast<std::size_t>(opt.intrinsics.height);
  if (w * h > render_max_frame_pixels) {
    ::hifes::detail::fail_limit(source, 0, 0,
                                "expected frames of at most " + std::to_string(render_max_frame_pixels) +
                                    " pixels, got " + std::to_string(w) + " x " + std::to_string(h));
  }
  const auto demo = sim::generate(script, seed);
  const double pixels = static_cast<double>(demo.track.frame_count()) * static_cast<double>(w * h);
  if (pixels > static_cast<double>(render_max_pixels)) {
    ::hifes::detail::fail_limit(source, 0, 0,
                                "expected at most " + std::to_string(render_max_pixels) +
                                    " pixels (frames x width x height) to render, found " +
                                    std::to_string(demo.track.frame_count()) + " frames x " +
                                    std::to_string(w) + " x " + std::to_string(h) +
                                    "; a shorter script or a smaller --size");
  }
  DemoRenderer renderer(script, demo, opt);
  ::hifes::make_directories(dir);
  ObjectsFile objects{renderer.models(), script.places};
  std::vector<FrameEntry> frames;
  for (std::size_t f = 0; f < renderer.frames(); ++f)
    frames.push_back(write_frame(dir, f, renderer.render(f, seed).frame, renderer.camera().world_T_camera));
  write_frame_directory(dir, renderer.camera(), objects, frames);
  ::hifes::write_file(dir + "/truth.txt", [&](std::ostream& o) { sim::write_truth(o, demo.truth); });
  return frames.size();
}
#else
    ;
#endif

}  // namespace hifes::perception
