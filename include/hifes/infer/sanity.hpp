// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Sanity diagnostics of a track: units and order mistakes that would otherwise give wrong
/// goals in silence (times in milliseconds, positions in millimetres, observations of a frame in
/// another object order), objects never seen, a gate that drops much of an object.

#include <hifes/detail/extern_template.hpp>
#include <hifes/detail/text.hpp>
#include <hifes/infer/gate.hpp>
#include <hifes/track/sequence.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace hifes {

/// @brief What a warning is about.
enum class WarningCode : std::uint8_t {
  FramePeriod,        ///< the median frame period is above 1 s or below 1 ms
  Speed,              ///< an object moves faster than a hand carries anything, for several frames
  Extent,             ///< a position or a place lies farther than 50 m from the origin
  GateDrops,          ///< the detection gate dropped more than a quarter of an object's detections
  NeverRecognized,    ///< an object is never seen
  SwappedIdentities,  ///< two objects exchange positions between two frames
  /// an object is seen more than a_disp from where it was without moving at v_thr or faster in
  /// between: its motion was too slow to be seen as motion (no event came of it)
  SlowMotion,
  /// an object ends outside every place, on or in nothing: it gets no goal (about the outcome,
  /// not the input: ObserveOptions::strict does not refuse it)
  NoPlace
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
    case WarningCode::SlowMotion: return "slow-motion";
    case WarningCode::NoPlace: return "no-place";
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

namespace detail {

// A sanity value as the warnings print it: rounded to 0.1 mm (or 0.1 ms).
inline std::string sanity_number(double v) { return format_rounded(v, 4); }

// The median frame period of @p seq (the upper median: the element at half the count in
// sorted order); nullopt with fewer than two frames.
template <typename Scalar>
std::optional<double> median_period(const TrackSequence<Scalar>& seq) {
  const std::size_t nf = seq.frame_count();
  if (nf < 2) return std::nullopt;
  const auto t = [&](std::size_t n) { return static_cast<double>(seq.times()[n]); };
  std::vector<double> dt(nf - 1);
  for (std::size_t n = 1; n < nf; ++n) dt[n - 1] = t(n) - t(n - 1);
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  return dt[dt.size() / 2];
}

// The same median of a growing track, one period at a time: the lower half in a max-heap, the
// rest in a min-heap whose least is the median. O(log frames) a frame.
class RunningMedian {
 public:
  void add(double x) {
    if (!upper_.empty() && x < upper_.front()) {
      push(lower_, x, std::less<double>{});
    } else {
      push(upper_, x, std::greater<double>{});
    }
    const std::size_t half = (lower_.size() + upper_.size()) / 2;
    while (lower_.size() > half) push(upper_, pop(lower_, std::less<double>{}), std::greater<double>{});
    while (lower_.size() < half) push(lower_, pop(upper_, std::greater<double>{}), std::less<double>{});
  }
  [[nodiscard]] std::optional<double> median() const {
    return upper_.empty() ? std::nullopt : std::optional<double>(upper_.front());
  }

 private:
  template <typename C>
  static void push(std::vector<double>& h, double x, C c) {
    h.push_back(x);
    std::push_heap(h.begin(), h.end(), c);
  }
  template <typename C>
  static double pop(std::vector<double>& h, C c) {
    std::pop_heap(h.begin(), h.end(), c);
    const double x = h.back();
    h.pop_back();
    return x;
  }
  std::vector<double> lower_, upper_;
};

// The frame period warning: a median period above max_period (times in milliseconds) or below
// min_period (microseconds, or repeated frames).
HIFES_INLINE void frame_period_warning(std::optional<double> period, double t0, const SanityLimits& lim,
                                       std::vector<Warning>& out)
#if HIFES_BODIES
{
  if (!period) return;
  const double median = *period;
  if (median > lim.max_period) {
    out.push_back({WarningCode::FramePeriod,
                   "the median frame period is " + sanity_number(median) +
                       " s, above 1 s: times look like milliseconds (a camera gives 10-60 frames per second)",
                   std::nullopt, 0, t0});
  } else if (median < lim.min_period) {
    out.push_back({WarningCode::FramePeriod,
                   "the median frame period is " + sanity_number(median) +
                       " s, below 1 ms: times look like microseconds, or frames are repeated",
                   std::nullopt, 0, t0});
  }
}
#else
    ;
#endif

// One frame-major pass over the observations (no copy): per object, the extent, the run of
// implausibly fast frame pairs and the count seen; per pair, the first exchange of positions.
// At most one warning of each code per object (or pair).
template <typename Scalar>
class SanityScan {
 public:
  using ObservationType = typename TrackSequence<Scalar>::ObservationType;
  std::vector<Warning> extent, speed, swaps;  ///< in frame order
  std::vector<std::size_t> seen;              ///< detections per object

  SanityScan() = default;
  SanityScan(const TrackSequence<Scalar>& seq, const SanityLimits& lim) { advance(seq, lim); }

  // Scans the frames of @p seq after those scanned before (a track that grows, as the
  // Observer's; the first call: all): the same as one scan of the whole track.
  void advance(const TrackSequence<Scalar>& seq, const SanityLimits& lim) {
    seq_ = &seq;
    lim_ = lim;
    if (frames_ == 0) {
      no_ = seq.object_count();
      seen.assign(no_, 0);
      fast_from_.assign(no_, 0);
      fast_run_.assign(no_, 0);
      extent_done_.assign(no_, 0);
      speed_done_.assign(no_, 0);
      swap_done_.assign(no_ > 1 ? no_ * (no_ - 1) / 2 : 0, 0);
    }
    for (std::size_t n = frames_; n < seq.frame_count(); ++n) {
      const ObservationType* cur = seq.frame(n).begin();
      const ObservationType* prev = n > 0 ? seq.frame(n - 1).begin() : nullptr;
      for (std::size_t k = 0; k < no_; ++k) object(n, k, cur[k], prev);
      if (prev != nullptr) pairs(n, cur, prev);
    }
    frames_ = seq.frame_count();
  }
  // The frames scanned.
  [[nodiscard]] std::size_t frames() const noexcept { return frames_; }

 private:
  double t(std::size_t n) const { return static_cast<double>(seq_->times()[n]); }
  const std::string& name(std::size_t k) const { return seq_->object_names()[k]; }

  void object(std::size_t n, std::size_t k, const ObservationType& o, const ObservationType* prev) {
    if (!o.recognized) {
      fast_run_[k] = 0;
      return;
    }
    ++seen[k];
    const Eigen::Vector3d p = o.position.template cast<double>();
    const double far = p.cwiseAbs().maxCoeff();
    if (!extent_done_[k] && far > lim_.max_extent) {
      extent_done_[k] = 1;
      extent.push_back({WarningCode::Extent,
                        "object '" + name(k) + "' is " + sanity_number(far) + " m from the origin at frame " +
                            std::to_string(n) + " (" + sanity_number(t(n)) +
                            " s), beyond 50 m: positions look like millimetres",
                        k, n, t(n)});
    }
    if (prev == nullptr || !prev[k].recognized || speed_done_[k]) return;
    if ((p - prev[k].position.template cast<double>()).norm() > lim_.max_speed * (t(n) - t(n - 1))) {
      if (fast_run_[k]++ == 0) fast_from_[k] = n - 1;
      if (fast_run_[k] == lim_.max_speed_frames) {
        speed_done_[k] = 1;
        speed.push_back(
            {WarningCode::Speed,
             "object '" + name(k) + "' moves faster than 5 m/s for " + std::to_string(fast_run_[k]) +
                 " frames from frame " + std::to_string(fast_from_[k]) + " (" +
                 sanity_number(t(fast_from_[k])) +
                 " s): positions look like millimetres, or times like seconds given in a larger unit",
             k, fast_from_[k], t(fast_from_[k])});
      }
    } else {
      fast_run_[k] = 0;
    }
  }

  void pairs(std::size_t n, const ObservationType* cur, const ObservationType* prev) {
    // A swap moves each of the two by more than (1 - swap_share) x their distance, at least
    // swap_min, in one frame (the triangle inequality): only such jumps are paired (with a
    // margin for rounding; every object when swap_share >= 1).
    const double share = std::abs(lim_.swap_share);
    const double jump =
        share < 1.0 && lim_.swap_min > 0.0 ? (1.0 - share) * lim_.swap_min * (1.0 - 1e-6) : 0.0;
    jumpers_.clear();
    for (std::size_t k = 0; k < no_; ++k) {
      if (!(cur[k].recognized && prev[k].recognized)) continue;
      const Eigen::Vector3d d =
          cur[k].position.template cast<double>() - prev[k].position.template cast<double>();
      if (jump == 0.0 || d.squaredNorm() >= jump * jump) jumpers_.push_back(k);
    }
    for (std::size_t x = 0; x < jumpers_.size(); ++x) {
      const std::size_t a = jumpers_[x];
      for (std::size_t y = x + 1; y < jumpers_.size(); ++y) {
        const std::size_t b = jumpers_[y];
        const std::size_t i = pair_index(ObjectPair{a, b}, no_);
        if (swap_done_[i]) continue;
        const Eigen::Vector3d a0 = prev[a].position.template cast<double>(),
                              b0 = prev[b].position.template cast<double>();
        const double sep2 = (a0 - b0).squaredNorm();
        if (sep2 < lim_.swap_min * lim_.swap_min) continue;
        const double limit2 = lim_.swap_share * lim_.swap_share * sep2;
        if ((cur[a].position.template cast<double>() - b0).squaredNorm() < limit2 &&
            (cur[b].position.template cast<double>() - a0).squaredNorm() < limit2) {
          swap_done_[i] = 1;
          swaps.push_back(
              {WarningCode::SwappedIdentities,
               "objects '" + name(a) + "' and '" + name(b) + "' exchange their positions between frames " +
                   std::to_string(n - 1) + " and " + std::to_string(n) + " (" + sanity_number(t(n)) +
                   " s): their identities look swapped (are a frame's observations in object order?)",
               a, n, t(n)});
        }
      }
    }
  }

  const TrackSequence<Scalar>* seq_ = nullptr;
  SanityLimits lim_;
  std::size_t frames_ = 0, no_ = 0;
  std::vector<std::size_t> fast_from_;
  std::vector<int> fast_run_;
  std::vector<std::uint8_t> extent_done_, speed_done_, swap_done_;
  std::vector<std::size_t> jumpers_;  // per frame: the objects that moved far enough to swap
};

}  // namespace detail

namespace detail {
// The warnings of @p seq from its scan and median period (sanity_warnings()).
template <typename Scalar>
std::vector<Warning> sanity_warnings_of(const TrackSequence<Scalar>& seq, const GateReport& gate,
                                        const SanityLimits& lim, const SanityScan<Scalar>& scan,
                                        std::optional<double> period) {
  std::vector<Warning> out;
  const std::size_t no = seq.object_count();
  const auto& names = seq.object_names();
  frame_period_warning(period, seq.empty() ? 0.0 : static_cast<double>(seq.times()[0]), lim, out);
  for (const auto& p : seq.places()) {
    const double far = std::max(p.min.template cast<double>().cwiseAbs().maxCoeff(),
                                p.max.template cast<double>().cwiseAbs().maxCoeff());
    if (far > lim.max_extent) {
      out.push_back({WarningCode::Extent,
                     "place '" + p.name + "' reaches " + sanity_number(far) +
                         " m from the origin, beyond 50 m: positions look like millimetres",
                     std::nullopt, std::nullopt, std::nullopt});
    }
  }
  out.insert(out.end(), scan.extent.begin(), scan.extent.end());
  out.insert(out.end(), scan.speed.begin(), scan.speed.end());
  for (std::size_t k = 0; k < no; ++k) {
    if (scan.seen[k] == 0) {
      out.push_back({WarningCode::NeverRecognized,
                     "object '" + names[k] + "' is never recognized: nothing can be learned of it", k,
                     std::nullopt, std::nullopt});
    }
  }
  std::vector<std::size_t> dropped(no, 0);
  for (const auto& d : gate.dropped) ++dropped[d.object];
  for (std::size_t k = 0; k < no; ++k) {
    if (scan.seen[k] > 0 &&
        static_cast<double>(dropped[k]) > lim.max_dropped * static_cast<double>(scan.seen[k])) {
      out.push_back({WarningCode::GateDrops,
                     "the detection gate dropped " + std::to_string(dropped[k]) + " of the " +
                         std::to_string(scan.seen[k]) + " detections of '" + names[k] +
                         "' (more than a quarter): check the units, or see --no-gate",
                     k, std::nullopt, std::nullopt});
    }
  }
  out.insert(out.end(), scan.swaps.begin(), scan.swaps.end());
  return out;
}

// sanity_warnings() with the default limits of a track that grows frame by frame (the
// Observer's): each call scans only the frames added since the last. Another track (other
// objects, fewer frames, another last scanned time) is scanned anew.
template <typename Scalar>
class SanityCache {
 public:
  std::vector<Warning> warnings(const TrackSequence<Scalar>& seq, const GateReport& gate) {
    const std::size_t done = scan_.frames();
    if (done > 0 && (seq.frame_count() < done || seq.object_count() != objects_ ||
                     static_cast<double>(seq.times()[done - 1]) != last_time_)) {
      scan_ = SanityScan<Scalar>();
      median_ = RunningMedian();
    }
    for (std::size_t n = std::max<std::size_t>(scan_.frames(), 1); n < seq.frame_count(); ++n)
      median_.add(static_cast<double>(seq.times()[n]) - static_cast<double>(seq.times()[n - 1]));
    scan_.advance(seq, limits_);
    objects_ = seq.object_count();
    last_time_ = seq.empty() ? 0.0 : static_cast<double>(seq.times().back());
    return sanity_warnings_of(seq, gate, limits_, scan_, median_.median());
  }

 private:
  SanityLimits limits_{};
  SanityScan<Scalar> scan_;
  RunningMedian median_;
  std::size_t objects_ = 0;
  double last_time_ = 0.0;
};
}  // namespace detail

/// @brief The sanity warnings of @p seq (and of the gate's @p gate report), in the order:
/// frame period, extent, speed, never recognized, gate drops, swapped identities; at most one
/// of each code per object (or pair). None on any correct demonstration of the tests.
template <typename Scalar>
[[nodiscard]] std::vector<Warning> sanity_warnings(const TrackSequence<Scalar>& seq,
                                                   const GateReport& gate = {},
                                                   const SanityLimits& lim = {}) {
  const detail::SanityScan<Scalar> scan(seq, lim);
  return detail::sanity_warnings_of(seq, gate, lim, scan, detail::median_period(seq));
}

}  // namespace hifes
