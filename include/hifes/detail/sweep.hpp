// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Sweep and prune along x: the pairs of a frame's points that may lie within a distance,
/// without testing every pair (detail; the detection gate and the raw state use it).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace hifes::detail {

/// Calls @p f(a, b), a < b, once for every pair of the points k < @p count with @p use(k) whose
/// x coordinates @p x(k) differ by less than @p reach: a superset of the pairs closer than
/// @p reach, which the caller tests exactly. Any pair closer than reach has |dx| < reach also in
/// floating point (|fl(xa - xb)| >= reach gives fl(dx^2) >= fl(reach^2), and a squared norm adds
/// only non-negative terms), so none is missed. The pairs come in no particular order.
/// @p order is scratch space, kept between calls to save its allocation. O(m log m + pairs
/// found) for m points used; O(m^2) only when they crowd within reach along x.
template <typename Use, typename X, typename F>
void sweep_pairs(std::size_t count, Use&& use, X&& x, double reach,
                 std::vector<std::pair<double, std::uint32_t>>& order, F&& f) {
  order.clear();
  for (std::size_t k = 0; k < count; ++k) {
    if (use(k)) order.emplace_back(static_cast<double>(x(k)), static_cast<std::uint32_t>(k));
  }
  std::sort(order.begin(), order.end());
  for (std::size_t i = 0; i < order.size(); ++i) {
    for (std::size_t j = i + 1; j < order.size() && order[j].first - order[i].first < reach; ++j) {
      const std::uint32_t a = order[i].second, b = order[j].second;
      f(std::min(a, b), std::max(a, b));
    }
  }
}

}  // namespace hifes::detail
