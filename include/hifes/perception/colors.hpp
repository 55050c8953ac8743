// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The colours the renderer gives objects (from a colour word in the name), and the
/// tracker models that match them.

#include <hifes/detail/extern_template.hpp>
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

namespace detail {
struct NamedColor {
  const char* word;
  Rgb rgb;
};
inline constexpr NamedColor palette[] = {{"red", {220, 30, 30}},     {"orange", {240, 140, 20}},
                                         {"yellow", {230, 210, 30}}, {"green", {40, 170, 60}},
                                         {"cyan", {30, 190, 200}},   {"blue", {40, 80, 220}},
                                         {"purple", {140, 50, 200}}, {"pink", {230, 60, 160}}};
/// Each name's palette index: its first colour word, else the first one no other object uses
/// (-1 when none is left).
HIFES_INLINE std::vector<int> palette_indices(const std::vector<std::string>& names)
#if HIFES_BODIES
{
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
#else
    ;
#endif
}  // namespace detail

/// @brief Why the renderer cannot colour @p names so that the tracker tells them apart: the
/// index of the object concerned and the message, or nullopt when it can (object_colors()).
[[nodiscard]] HIFES_INLINE std::optional<std::pair<std::size_t, std::string>> color_fault(
    const std::vector<std::string>& names)
#if HIFES_BODIES
{
  const auto which = detail::palette_indices(names);
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (which[k] < 0)
      return std::make_pair(
          k, "expected at most 8 objects without a colour word the tracker could tell apart, found '" +
                 names[k] + "' beyond them");
    for (std::size_t j = 0; j < k; ++j)
      if (which[k] == which[j])
        return std::make_pair(k, "expected objects of distinct colours, found '" + names[j] + "' and '" +
                                     names[k] + "' of the same colour (" + detail::palette[which[k]].word +
                                     "): the tracker could not tell them apart");
  }
  return std::nullopt;
}
#else
    ;
#endif

/// @brief The colour the renderer gives an object: from a colour word in its name (red, orange,
/// yellow, green, cyan, blue, purple, pink), else the first palette colour no other object uses.
/// @throws InvalidArgument with color_fault()'s message when two objects would share a colour.
[[nodiscard]] HIFES_INLINE std::vector<Rgb> object_colors(const std::vector<std::string>& names)
#if HIFES_BODIES
{
  if (const auto fault = color_fault(names))
    ::hifes::detail::fail_precondition("object_colors", fault->second);
  std::vector<Rgb> out;
  for (int w : detail::palette_indices(names)) out.push_back(detail::palette[w].rgb);
  return out;
}
#else
    ;
#endif

/// @brief The person's skin, drawn for hands and arms.
inline constexpr Rgb skin_color{225, 175, 150};

/// @brief The tracker's model of an object the renderer draws in @p rgb: hue within 12 degrees,
/// saturation at least 0.55 (skin and furniture stay below), value at least 0.2; the size gate
/// from the object's shape (see docs/perception.md).
[[nodiscard]] HIFES_INLINE ObjectModel model_for(const sim::SimObject& o, Rgb rgb)
#if HIFES_BODIES
{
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
  m.size.min_extent = mm(m.size.min_extent), m.size.max_extent = mm(m.size.max_extent),
  m.size.min_area = mm(m.size.min_area);
  return m;
}
#else
    ;
#endif

}  // namespace hifes::perception
