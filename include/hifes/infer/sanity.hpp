// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Sanity diagnostics of a track: units and order mistakes that would otherwise give wrong
/// goals in silence (times in milliseconds, positions in millimetres, observations of a frame in
/// another object order), objects never seen, a gate that drops much of an object.

#include <hifes/detail/text.hpp>
#include <hifes/infer/gate.hpp>
#include <hifes/track/sequence.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace hifes {

/// @brief What a warning is about.
enum class WarningCode : std::uint8_t {
  FramePeriod,       ///< the median frame period is above 1 s or below 1 ms
  Speed,             ///< an object moves faster than a hand carries anything, for several frames
  Extent,            ///< a position or a place lies farther than 50 m from the origin
  GateDrops,         ///< the detection gate dropped more than a quarter of an object's detections
  NeverRecognized,   ///< an object is never seen
  SwappedIdentities  ///< two objects exchange positions between two frames
};

/// @brief The name of a WarningCode as reports and JSON print it.
[[nodiscard]] constexpr const char* to_string(WarningCode c) noexcept {
  switch (c) {
    case WarningCode::FramePeriod: return "frame-period";
    case WarningCode::Speed: return "speed";
    case WarningCode::Extent: return "extent";
    case WarningCode::GateDrops: return "gate-drops";
    case WarningCode::NeverRecognized: return "never-recognized";
    case WarningCode::SwappedIdentities: return "swapped-identities";
  }
  return "?";
}

/// @brief One diagnostic: its code, a message for people, and where (each when it applies).
struct Warning {
  WarningCode code = WarningCode::FramePeriod;  ///< what kind of implausibility
  std::string message;                ///< one line for a person: what was found, where, and what it suggests
  std::optional<std::size_t> object;  ///< the object it is about, if one
  std::optional<std::size_t> frame;   ///< the frame where it was found, if one
  std::optional<double> time;         ///< the time of that frame (s), if one
};

/// @brief The plausibility limits of sanity_warnings(): a tabletop filmed by a camera.
struct SanityLimits {
  double max_period = 1.0;    ///< s: a camera gives at least 1 frame per second
  double min_period = 0.001;  ///< s: and at most 1000
  double max_speed = 5.0;     ///< m/s: faster than a hand carries anything...
  int max_speed_frames = 3;   ///< ...for this many consecutive frame pairs
  double max_extent = 50.0;   ///< m from the origin
  double max_dropped = 0.25;  ///< share of an object's detections the gate may drop
  double swap_share = 0.2;    ///< a swap lands within this share of the pair's distance...
  double swap_min = 0.05;     ///< ...of two objects at least this far apart (m)
};

/// @brief The sanity warnings of @p seq (and of the gate's @p gate report), in the order:
/// frame period, extent, speed, never recognized, gate drops, swapped identities; at most one
/// of each code per object (or pair). None on any correct demonstration of the tests.
template <typename Scalar>
[[nodiscard]] std::vector<Warning> sanity_warnings(const TrackSequence<Scalar>& seq,
                                                   const GateReport& gate = {},
                                                   const SanityLimits& lim = {}) {
  using ObservationType = typename TrackSequence<Scalar>::ObservationType;
  std::vector<Warning> out;
  const std::size_t nf = seq.frame_count(), no = seq.object_count();
  const auto& names = seq.object_names();
  const auto t = [&](std::size_t n) { return static_cast<double>(seq.times()[n]); };
  const auto num = [](double v) { return detail::format_number(std::round(v * 1e4) / 1e4); };
  if (nf >= 2) {
    std::vector<double> dt(nf - 1);
    for (std::size_t n = 1; n < nf; ++n) dt[n - 1] = t(n) - t(n - 1);
    std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
    const double median = dt[dt.size() / 2];
    if (median > lim.max_period) {
      out.push_back(
          {WarningCode::FramePeriod,
           "the median frame period is " + num(median) +
               " s, above 1 s: times look like milliseconds (a camera gives 10-60 frames per second)",
           std::nullopt, 0, t(0)});
    } else if (median < lim.min_period) {
      out.push_back({WarningCode::FramePeriod,
                     "the median frame period is " + num(median) +
                         " s, below 1 ms: times look like microseconds, or frames are repeated",
                     std::nullopt, 0, t(0)});
    }
  }
  for (const auto& p : seq.places()) {
    const double far = std::max(p.min.template cast<double>().cwiseAbs().maxCoeff(),
                                p.max.template cast<double>().cwiseAbs().maxCoeff());
    if (far > lim.max_extent) {
      out.push_back({WarningCode::Extent,
                     "place '" + p.name + "' reaches " + num(far) +
                         " m from the origin, beyond 50 m: positions look like millimetres",
                     std::nullopt, std::nullopt, std::nullopt});
    }
  }
  // One frame-major pass over the observations (no copy): per object, the extent, the run of
  // implausibly fast frame pairs and the count seen; per pair, the first exchange of positions.
  std::vector<std::size_t> seen(no, 0), dropped(no, 0), fast_from(no, 0);
  std::vector<int> fast_run(no, 0);
  std::vector<std::uint8_t> extent_done(no, 0), speed_done(no, 0),
      swap_done(no > 1 ? no * (no - 1) / 2 : 0, 0);
  std::vector<Warning> extent, speed, swaps;
  const ObservationType* prev = nullptr;
  for (std::size_t n = 0; n < nf; ++n) {
    const ObservationType* cur = seq.frame(n).begin();
    for (std::size_t k = 0; k < no; ++k) {
      const auto& o = cur[k];
      if (!o.recognized) {
        fast_run[k] = 0;
        continue;
      }
      ++seen[k];
      const Eigen::Vector3d p = o.position.template cast<double>();
      const double far = p.cwiseAbs().maxCoeff();
      if (!extent_done[k] && far > lim.max_extent) {
        extent_done[k] = 1;
        extent.push_back({WarningCode::Extent,
                          "object '" + names[k] + "' is " + num(far) + " m from the origin at frame " +
                              std::to_string(n) + " (" + num(t(n)) +
                              " s), beyond 50 m: positions look like millimetres",
                          k, n, t(n)});
      }
      if (prev == nullptr || !prev[k].recognized || speed_done[k]) continue;
      if ((p - prev[k].position.template cast<double>()).norm() > lim.max_speed * (t(n) - t(n - 1))) {
        if (fast_run[k]++ == 0) fast_from[k] = n - 1;
        if (fast_run[k] == lim.max_speed_frames) {
          speed_done[k] = 1;
          speed.push_back(
              {WarningCode::Speed,
               "object '" + names[k] + "' moves faster than 5 m/s for " + std::to_string(fast_run[k]) +
                   " frames from frame " + std::to_string(fast_from[k]) + " (" + num(t(fast_from[k])) +
                   " s): positions look like millimetres, or times like seconds given in a larger unit",
               k, fast_from[k], t(fast_from[k])});
        }
      } else {
        fast_run[k] = 0;
      }
    }
    if (prev != nullptr) {
      std::size_t i = 0;
      for (std::size_t a = 0; a < no; ++a) {
        for (std::size_t b = a + 1; b < no; ++b, ++i) {
          if (swap_done[i] ||
              !(cur[a].recognized && cur[b].recognized && prev[a].recognized && prev[b].recognized))
            continue;
          const Eigen::Vector3d a0 = prev[a].position.template cast<double>(),
                                b0 = prev[b].position.template cast<double>();
          const double sep2 = (a0 - b0).squaredNorm();
          if (sep2 < lim.swap_min * lim.swap_min) continue;
          const double limit2 = lim.swap_share * lim.swap_share * sep2;
          if ((cur[a].position.template cast<double>() - b0).squaredNorm() < limit2 &&
              (cur[b].position.template cast<double>() - a0).squaredNorm() < limit2) {
            swap_done[i] = 1;
            swaps.push_back(
                {WarningCode::SwappedIdentities,
                 "objects '" + names[a] + "' and '" + names[b] +
                     "' exchange their positions between frames " + std::to_string(n - 1) + " and " +
                     std::to_string(n) + " (" + num(t(n)) +
                     " s): their identities look swapped (are a frame's observations in object order?)",
                 a, n, t(n)});
          }
        }
      }
    }
    prev = cur;
  }
  out.insert(out.end(), extent.begin(), extent.end());
  out.insert(out.end(), speed.begin(), speed.end());
  for (std::size_t k = 0; k < no; ++k) {
    if (seen[k] == 0) {
      out.push_back({WarningCode::NeverRecognized,
                     "object '" + names[k] + "' is never recognized: nothing can be learned of it", k,
                     std::nullopt, std::nullopt});
    }
  }
  for (const auto& d : gate.dropped) ++dropped[d.object];
  for (std::size_t k = 0; k < no; ++k) {
    if (seen[k] > 0 && static_cast<double>(dropped[k]) > lim.max_dropped * static_cast<double>(seen[k])) {
      out.push_back({WarningCode::GateDrops,
                     "the detection gate dropped " + std::to_string(dropped[k]) + " of the " +
                         std::to_string(seen[k]) + " detections of '" + names[k] +
                         "' (more than a quarter): check the units, or see --no-gate",
                     k, std::nullopt, std::nullopt});
    }
  }
  out.insert(out.end(), swaps.begin(), swaps.end());
  return out;
}

}  // namespace hifes
