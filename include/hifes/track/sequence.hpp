// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief TrackSequence: what an object tracker saw, frame by frame, plus the places and parameters.

#include <hifes/detail/extern_template.hpp>
#include <hifes/detail/frame_vector.hpp>
#include <hifes/errors.hpp>
#include <hifes/track/names.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace hifes {

/// @brief std::optional<Scalar>'s interface held in one Scalar (float or double): an empty one
/// is a NaN with a payload of its own, so any other value, a NaN included, is a value.
///
/// Observation's visible fraction is one: an Observation is then 40 bytes rather than 48 (the
/// track of an hour at 100 objects is 80 MiB less). It converts from a Scalar, std::nullopt and
/// std::optional<Scalar>, and to std::optional<Scalar>; compares like std::optional (an empty one
/// equals an empty one, a NaN value equals nothing).
template <typename Scalar>
class CompactOptional {
  static_assert(std::is_same<Scalar, float>::value || std::is_same<Scalar, double>::value,
                "CompactOptional holds a float or a double");
  using Bits = std::conditional_t<sizeof(Scalar) == 4, std::uint32_t, std::uint64_t>;
  // A quiet NaN with a payload arithmetic never makes (it makes the default NaN, or passes one on).
  static constexpr Bits empty_bits = sizeof(Scalar) == 4 ? Bits(0x7fc0e3f1u) : Bits(0x7ff8e3f1c0de5eedull);
  static Scalar empty_value() noexcept {
    Scalar v;
    std::memcpy(&v, &empty_bits, sizeof v);
    return v;
  }

 public:
  /// @brief The held type.
  using value_type = Scalar;
  /// @brief Empty.
  CompactOptional() noexcept : v_(empty_value()) {}
  /// @brief Empty.
  CompactOptional(std::nullopt_t) noexcept : v_(empty_value()) {}  // NOLINT: implicit, as std::optional
  /// @brief Holding @p v (a NaN is a value: the track's checks refuse it with its place).
  CompactOptional(Scalar v) noexcept : v_(v) {  // NOLINT: implicit, as std::optional
    if (is_empty_bits(v_)) v_ = std::numeric_limits<Scalar>::quiet_NaN();
  }
  /// @brief Holding what @p o holds, or empty.
  CompactOptional(const std::optional<Scalar>& o) noexcept  // NOLINT: implicit
      : CompactOptional(o ? CompactOptional(*o) : CompactOptional()) {}

  /// @brief True when holding a value.
  [[nodiscard]] bool has_value() const noexcept { return !is_empty_bits(v_); }
  /// @brief has_value().
  explicit operator bool() const noexcept { return has_value(); }
  /// @brief The value (unchecked: has_value()).
  [[nodiscard]] Scalar operator*() const noexcept { return v_; }
  /// @brief The value. @throws std::bad_optional_access when empty.
  [[nodiscard]] Scalar value() const {
    if (!has_value()) throw std::bad_optional_access();
    return v_;
  }
  /// @brief The value, or @p fallback when empty.
  [[nodiscard]] Scalar value_or(Scalar fallback) const noexcept { return has_value() ? v_ : fallback; }
  /// @brief Empties it.
  void reset() noexcept { v_ = empty_value(); }
  /// @brief As a std::optional.
  operator std::optional<Scalar>() const {  // NOLINT: implicit
    return has_value() ? std::optional<Scalar>(v_) : std::nullopt;
  }

  /// @brief Both empty, or both holding equal values.
  friend bool operator==(const CompactOptional& a, const CompactOptional& b) noexcept {
    return a.has_value() == b.has_value() && (!a.has_value() || a.v_ == b.v_);
  }
  /// @brief Not operator==.
  friend bool operator!=(const CompactOptional& a, const CompactOptional& b) noexcept { return !(a == b); }
  /// @brief True when empty.
  friend bool operator==(const CompactOptional& a, std::nullopt_t) noexcept { return !a.has_value(); }
  /// @brief True when holding a value.
  friend bool operator!=(const CompactOptional& a, std::nullopt_t) noexcept { return a.has_value(); }
  /// @brief True when empty.
  friend bool operator==(std::nullopt_t, const CompactOptional& a) noexcept { return !a.has_value(); }
  /// @brief True when holding a value.
  friend bool operator!=(std::nullopt_t, const CompactOptional& a) noexcept { return a.has_value(); }
  /// @brief True when holding a value equal to @p v.
  friend bool operator==(const CompactOptional& a, Scalar v) noexcept { return a.has_value() && a.v_ == v; }
  /// @brief a == v.
  friend bool operator==(Scalar v, const CompactOptional& a) noexcept { return a == v; }
  /// @brief Not operator==.
  friend bool operator!=(const CompactOptional& a, Scalar v) noexcept { return !(a == v); }
  /// @brief Not operator==.
  friend bool operator!=(Scalar v, const CompactOptional& a) noexcept { return !(a == v); }
  /// @brief As a == b with @p b made a CompactOptional (std's mixed comparison would take an
  /// empty b as unequal to anything).
  friend bool operator==(const CompactOptional& a, const std::optional<Scalar>& b) noexcept {
    return a == CompactOptional(b);
  }
  /// @brief b == a.
  friend bool operator==(const std::optional<Scalar>& b, const CompactOptional& a) noexcept { return a == b; }
  /// @brief Not operator==.
  friend bool operator!=(const CompactOptional& a, const std::optional<Scalar>& b) noexcept {
    return !(a == b);
  }
  /// @brief Not operator==.
  friend bool operator!=(const std::optional<Scalar>& b, const CompactOptional& a) noexcept {
    return !(a == b);
  }

 private:
  static bool is_empty_bits(Scalar v) noexcept {
    Bits b;
    std::memcpy(&b, &v, sizeof b);
    return b == empty_bits;
  }
  Scalar v_;
};

/// @brief One object in one frame: recognized or not, and where (metres, in the sequence's frame).
///
/// Invariant (kept by TrackSequence): when not recognized, position is zero and visible_fraction
/// empty; neither carries meaning.
template <typename Scalar>
struct Observation {
  /// @brief A position of the scalar type.
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  Vector3 position = Vector3::Zero();  ///< the object's position (m); zero when not recognized
  /// Fraction of the object the tracker saw (0..1), where the tracker reports it (an extension).
  CompactOptional<Scalar> visible_fraction;
  bool recognized = false;  ///< the tracker detected the object in this frame

  /// @brief A detection at @p p.
  [[nodiscard]] static Observation seen(const Vector3& p) { return Observation{p, std::nullopt, true}; }
  /// @brief No detection.
  [[nodiscard]] static Observation unseen() { return Observation{}; }

  /// @brief Equal when every field is equal.
  friend bool operator==(const Observation& a, const Observation& b) {
    return a.recognized == b.recognized && a.position == b.position &&
           a.visible_fraction == b.visible_fraction;
  }
  /// @brief Not operator==.
  friend bool operator!=(const Observation& a, const Observation& b) { return !(a == b); }
};

/// @brief An axis-aligned region known in advance (a table, a shelf): the `at` places.
template <typename Scalar>
struct Place {
  /// @brief A position of the scalar type.
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  std::string name;               ///< the place's name (lower case)
  Vector3 min = Vector3::Zero();  ///< the region's lower corner (m)
  Vector3 max = Vector3::Zero();  ///< the region's upper corner (m)

  /// @brief True when @p p lies inside the closed box [min, max].
  [[nodiscard]] bool contains(const Vector3& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
  /// @brief Equal when every field is equal.
  friend bool operator==(const Place& a, const Place& b) {
    return a.name == b.name && a.min == b.min && a.max == b.max;
  }
  /// @brief Not operator==.
  friend bool operator!=(const Place& a, const Place& b) { return !(a == b); }
};

/// @brief Upper bounds that keep a sequence within memory; a larger input is refused, not tried.
struct SequenceLimits {
  /// Most objects in one sequence.
  static constexpr std::size_t max_objects = 10000;
  /// Most stored observations (frames x objects): 2^27, about 3 GiB of double observations.
  static constexpr std::size_t max_observations = std::size_t{1} << 27;
};

/// @brief What the inference will hold in memory, and refuses beyond.
///
/// Memory is about 140 bytes per object and frame (positions, velocities, estimates, the object
/// timelines), 13 per stored pair and frame (three pair timelines with their sources; a pair is
/// stored when its objects come closer than d_near, see StateSet) and 4 per pair: with the
/// limits below, at most about 3.2 GiB.
struct InferenceLimits {
  /// Most object pairs (1,448 objects make 1,047,628).
  static constexpr std::size_t max_pairs = std::size_t{1} << 20;
  /// Most objects x frames (for example 100 objects over 167,772 frames, 93 minutes at 30 Hz).
  static constexpr std::size_t max_object_frames = std::size_t{1} << 24;
  /// Most stored pairs x frames (for example 45 interacting pairs over 1.49 million frames).
  static constexpr std::size_t max_pair_frames = std::size_t{1} << 26;
};

/// @brief @throws LimitError if @p objects x @p frames exceed InferenceLimits (its pairs, or its
/// objects x frames), located at @p source and @p line (the track file and the row that went
/// beyond; line 0: the whole input).
HIFES_INLINE void check_inference_size(std::size_t objects, std::size_t frames,
                                       const std::string& source = "inference", std::size_t line = 0)
#if HIFES_BODIES
{
  const std::size_t pairs = objects > 1 ? objects * (objects - 1) / 2 : 0;
  if (pairs > InferenceLimits::max_pairs) {
    detail::fail_limit(source, line, 0,
                       "expected at most " + std::to_string(InferenceLimits::max_pairs) +
                           " object pairs (1448 objects) for inference, found " + std::to_string(objects) +
                           " objects, " + std::to_string(pairs) + " pairs");
  }
  if (objects != 0 && frames > InferenceLimits::max_object_frames / objects) {
    detail::fail_limit(source, line, 0,
                       "expected at most " + std::to_string(InferenceLimits::max_object_frames) +
                           " objects x frames for inference (about 2.2 GiB), found " +
                           std::to_string(objects) + " objects x " + std::to_string(frames) + " frames");
  }
}
#else
    ;
#endif

/// @brief @throws LimitError if @p stored pairs (those whose objects come within d_near, or every
/// pair with PairStorage::All) x @p frames exceed InferenceLimits::max_pair_frames.
HIFES_INLINE void check_stored_pairs(std::size_t stored, std::size_t frames,
                                     const std::string& source = "inference")
#if HIFES_BODIES
{
  if (stored != 0 && frames > InferenceLimits::max_pair_frames / stored) {
    detail::fail_limit(source, 0, 0,
                       "expected at most " + std::to_string(InferenceLimits::max_pair_frames) +
                           " stored pairs x frames for inference (about 0.9 GiB), found " +
                           std::to_string(stored) + " stored pairs x " + std::to_string(frames) +
                           " frames (a pair is stored when its objects come within d_near)");
  }
}
#else
    ;
#endif

/// @brief The tracker's output: named objects, timed frames, and per object per frame an Observation.
///
/// Class invariant: object names are valid, lower case and distinct; frame times are finite and
/// strictly increasing; every frame holds exactly one observation per object; a recognized
/// observation has a finite position; a visible fraction lies in [0, 1]; places have min <= max.
/// Every mutator checks its arguments and throws InvalidArgument, leaving the sequence unchanged.
///
/// Frames can be appended one at a time (a tracker running live) or read from a file
/// (`<hifes/track/io.hpp>`).
template <typename Scalar = double>
class TrackSequence {
 public:
  /// @brief A position of the scalar type.
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  /// @brief An observation of the scalar type.
  using ObservationType = Observation<Scalar>;
  /// @brief A place of the scalar type.
  using PlaceType = Place<Scalar>;

  /// @brief A read-only view of one frame: its time and one observation per object.
  class FrameView {
   public:
    /// @brief Frame @p index of @p seq (the sequence must outlive the view).
    FrameView(const TrackSequence* seq, std::size_t index) : seq_(seq), index_(index) {}
    /// @brief The frame's index.
    [[nodiscard]] std::size_t index() const noexcept { return index_; }
    /// @brief The frame's time (s).
    [[nodiscard]] Scalar time() const { return seq_->times_[index_]; }
    /// @brief The number of observations: one per object.
    [[nodiscard]] std::size_t size() const noexcept { return seq_->names_.size(); }
    /// @brief The observation of @p object. @throws InvalidArgument if out of range.
    [[nodiscard]] const ObservationType& operator[](std::size_t object) const {
      return seq_->at(index_, object);
    }
    /// @brief The first observation (object 0).
    [[nodiscard]] const ObservationType* begin() const { return data(); }
    /// @brief Past the last observation.
    [[nodiscard]] const ObservationType* end() const { return data() + size(); }

   private:
    [[nodiscard]] const ObservationType* data() const { return seq_->row(index_); }
    const TrackSequence* seq_;
    std::size_t index_;
  };

  /// @brief Iterates over the frames of a sequence.
  class FrameIterator {
   public:
    /// @brief What the iterator gives.
    using value_type = FrameView;
    /// @brief The distance between two iterators.
    using difference_type = std::ptrdiff_t;
    /// @brief At frame @p i of @p seq.
    FrameIterator(const TrackSequence* seq, std::size_t i) : seq_(seq), i_(i) {}
    /// @brief The frame it is at.
    FrameView operator*() const { return FrameView(seq_, i_); }
    /// @brief To the next frame.
    FrameIterator& operator++() {
      ++i_;
      return *this;
    }
    /// @brief At the same frame of the same sequence.
    bool operator==(const FrameIterator& o) const { return i_ == o.i_ && seq_ == o.seq_; }
    /// @brief Not operator==.
    bool operator!=(const FrameIterator& o) const { return !(*this == o); }

   private:
    const TrackSequence* seq_;
    std::size_t i_;
  };

  TrackSequence() = default;

  /// @brief A sequence of the named objects with no frames yet.
  /// @throws InvalidArgument on an invalid or repeated name, or more than SequenceLimits::max_objects.
  explicit TrackSequence(const std::vector<std::string>& object_names) {
    HIFES_REQUIRE(object_names.size() <= SequenceLimits::max_objects,
                  "expected at most " + std::to_string(SequenceLimits::max_objects) + " objects, got " +
                      std::to_string(object_names.size()));
    std::vector<std::string> names;
    names.reserve(object_names.size());
    for (const auto& n : object_names) {
      std::string c = canonical_name(n);
      HIFES_REQUIRE(std::find(names.begin(), names.end(), c) == names.end(),
                    "object name '" + c + "' is given twice");
      names.push_back(std::move(c));
    }
    names_ = std::move(names);
    // Frames per chunk: a power of two, chunks of at most 8 MiB (one frame at least; 65,536 frames at most).
    const std::size_t frame_bytes = std::max<std::size_t>(1, names_.size()) * sizeof(ObservationType);
    while (shift_ < 16 && (std::size_t{2} << shift_) * frame_bytes <= (std::size_t{1} << 23)) ++shift_;
  }

  // --- objects -------------------------------------------------------------------------------
  /// @brief The number of objects.
  [[nodiscard]] std::size_t object_count() const noexcept { return names_.size(); }
  /// @brief The object names (lower case), in order.
  [[nodiscard]] const std::vector<std::string>& object_names() const noexcept { return names_; }
  /// @brief The name of @p object. @throws InvalidArgument if out of range.
  [[nodiscard]] const std::string& object_name(std::size_t object) const {
    HIFES_REQUIRE(object < names_.size(), "object index " + std::to_string(object) + " out of range (" +
                                              std::to_string(names_.size()) + " objects)");
    return names_[object];
  }
  /// @brief The index of the object named @p name (case-insensitive), or nullopt.
  [[nodiscard]] std::optional<std::size_t> find_object(std::string_view name) const {
    const std::string c = to_lower_name(name);
    for (std::size_t i = 0; i < names_.size(); ++i) {
      if (names_[i] == c) return i;
    }
    return std::nullopt;
  }
  /// @brief The index of the object named @p name. @throws InvalidArgument if there is none.
  [[nodiscard]] std::size_t object_index(std::string_view name) const {
    const auto i = find_object(name);
    if (!i) detail::fail_precondition("object_index", "unknown object '" + std::string(name) + "'");
    return *i;
  }

  // --- frames --------------------------------------------------------------------------------
  /// @brief The number of frames.
  [[nodiscard]] std::size_t frame_count() const noexcept { return times_.size(); }
  /// @brief True when there is no frame.
  [[nodiscard]] bool empty() const noexcept { return times_.empty(); }
  /// @brief The time of @p frame (s). @throws InvalidArgument if out of range.
  [[nodiscard]] Scalar time(std::size_t frame) const {
    if (frame >= times_.size())  // a released frame's time is kept
      detail::fail_precondition("time", "frame index " + std::to_string(frame) + " out of range (" +
                                            std::to_string(times_.size()) + " frames)");
    return times_[frame];
  }
  /// @brief The time of every frame (s), increasing.
  [[nodiscard]] const std::vector<Scalar>& times() const noexcept { return times_; }
  /// @brief The observation of @p object in @p frame. @throws InvalidArgument when out of range.
  [[nodiscard]] const ObservationType& at(std::size_t frame, std::size_t object) const {
    check_frame(frame, "at");
    HIFES_REQUIRE(object < names_.size(), "object index " + std::to_string(object) + " out of range (" +
                                              std::to_string(names_.size()) + " objects)");
    return row(frame)[object];
  }
  /// @brief The observations of frame @p frame, one per object in object order, contiguous: for
  /// loops that need no range check per access (unchecked: @p frame < frame_count()).
  ///
  /// The frames are stored in chunks of a fixed number of frames (at most 8 MiB each), so a
  /// sequence that grows frame by frame is never copied as a whole, and two frames' rows are
  /// not contiguous with each other.
  [[nodiscard]] const ObservationType* row(std::size_t frame) const noexcept {
    HIFES_FRAME_CHECK(frame >= first_held_frame());
    return chunks_[frame >> shift_].data() + (frame & ((std::size_t{1} << shift_) - 1)) * names_.size();
  }
  /// @brief A view of frame @p index. @throws InvalidArgument if out of range.
  [[nodiscard]] FrameView frame(std::size_t index) const {
    check_frame(index, "frame");
    return FrameView(this, index);
  }
  /// @brief The first frame.
  [[nodiscard]] FrameIterator begin() const { return FrameIterator(this, 0); }
  /// @brief Past the last frame.
  [[nodiscard]] FrameIterator end() const { return FrameIterator(this, times_.size()); }

  /// @brief Appends one frame: @p observations holds one entry per object, in object order.
  /// @throws InvalidArgument if the time is not finite or not after the last frame's, the count is
  ///         not object_count(), a recognized position is not finite, or a visible fraction is
  ///         outside [0, 1]. The sequence is unchanged then.
  void append_frame(Scalar time, const std::vector<ObservationType>& observations) {
    HIFES_REQUIRE(!names_.empty(), "the sequence has no objects; construct it with object names");
    HIFES_REQUIRE(std::isfinite(time), "expected a finite time, got " + std::to_string(time));
    HIFES_REQUIRE(times_.empty() || time > times_.back(),
                  "expected time after " + std::to_string(times_.back()) + ", got " + std::to_string(time) +
                      " (frame " + std::to_string(times_.size()) + ")");
    HIFES_REQUIRE(observations.size() == names_.size(), "expected " + std::to_string(names_.size()) +
                                                            " observations (one per object), got " +
                                                            std::to_string(observations.size()));
    HIFES_REQUIRE(
        (times_.size() + 1 - first_held_frame()) * names_.size() <= SequenceLimits::max_observations,
        "sequence would exceed " + std::to_string(SequenceLimits::max_observations) + " observations");
    for (std::size_t k = 0; k < observations.size(); ++k) {
      const auto& o = observations[k];
      HIFES_REQUIRE(!o.recognized || o.position.allFinite(),
                    "object '" + names_[k] + "' is recognized with a non-finite position");
      HIFES_REQUIRE(
          !o.visible_fraction || (*o.visible_fraction >= Scalar(0) && *o.visible_fraction <= Scalar(1)),
          "object '" + names_[k] + "' has a visible fraction outside [0, 1]");
    }
    const std::size_t per = names_.size() << shift_;  // observations per chunk
    if (chunks_.empty() || chunks_.back().size() == per) {
      chunks_.emplace_back();
      if (chunks_.size() > 1) chunks_.back().reserve(per);  // the first grows with a short sequence
    }
    auto& chunk = chunks_.back();
    if (chunk.size() + names_.size() > chunk.capacity())
      chunk.reserve(std::min(per, std::max(2 * chunk.capacity(), chunk.size() + names_.size())));
    times_.push_back(time);
    for (const auto& o : observations) {
      ObservationType c = o;
      if (!c.recognized) {
        c.position.setZero();
        c.visible_fraction.reset();
      }
      chunk.push_back(c);
    }
  }

  /// @brief Releases the observations of the frames before @p frame, in whole chunks of frames
  /// (at most 8 MiB each; the chunk being filled is kept): for a stream that never ends (an
  /// Observer keeping only the history it may still read). Their times stay; their
  /// observations may not be read any more (at(), frame() and mask() refuse them; row() must not
  /// be given them); SequenceLimits count the frames held.
  void release_before(std::size_t frame) {
    const std::size_t c = std::min(frame, times_.size()) >> shift_;
    for (std::size_t i = released_; i < c && i + 1 < chunks_.size(); ++i) {
      std::vector<ObservationType>().swap(chunks_[i]);
      released_ = i + 1;
    }
  }
  /// @brief The first frame whose observations are held (0 unless release_before() released some).
  [[nodiscard]] std::size_t first_held_frame() const noexcept { return released_ << shift_; }

  /// @brief Masks one observation: @p object becomes unrecognized in @p frame (a missed
  /// detection), as if the tracker had not reported it. For studies and tests that edit a
  /// sequence in place (the places, parameters and other observations are kept).
  /// @throws InvalidArgument when the frame or the object is out of range (or released).
  void mask(std::size_t frame, std::size_t object) {
    check_frame(frame, "mask");
    HIFES_REQUIRE(object < names_.size(), "object index " + std::to_string(object) + " out of range (" +
                                              std::to_string(names_.size()) + " objects)");
    mutable_row(frame)[object] = ObservationType::unseen();
  }
  /// @brief Masks every observation of @p frame (the tracker lost the whole frame; its time stays).
  /// @throws InvalidArgument when the frame is out of range.
  void mask_frame(std::size_t frame) {
    check_frame(frame, "mask_frame");
    for (std::size_t k = 0; k < names_.size(); ++k) mutable_row(frame)[k] = ObservationType::unseen();
  }

  /// @brief Reserves storage for @p frames frames (a hint, as std::vector::reserve).
  void reserve_frames(std::size_t frames) {
    if (names_.empty() || frames > SequenceLimits::max_observations / names_.size()) return;
    times_.reserve(frames);
    chunks_.reserve((frames >> shift_) + 1);
    if (frames <= times_.size()) return;
    // The chunk being filled: room for the frames to come, up to its size (later chunks are
    // allocated whole as they begin).
    if (chunks_.empty()) chunks_.emplace_back();
    auto& chunk = chunks_.back();
    const std::size_t per = names_.size() << shift_;
    if (chunk.size() < per)
      chunk.reserve(std::min(per, chunk.size() + (frames - times_.size()) * names_.size()));
  }

  // --- places, parameters, frame name --------------------------------------------------------
  /// @brief This sequence without its frames: the same objects, places, parameters and frame
  /// name (what an Observer, or a reader of frames as they arrive, starts from).
  [[nodiscard]] TrackSequence header() const {
    TrackSequence h(names_);
    h.places_ = places_;
    h.params_ = params_;
    h.frame_ = frame_;
    return h;
  }
  /// @brief The places, in the order given.
  [[nodiscard]] const std::vector<PlaceType>& places() const noexcept { return places_; }
  /// @brief Adds a place. @throws InvalidArgument on a bad or repeated name, non-finite or min > max.
  void add_place(const std::string& name, const Vector3& min, const Vector3& max) {
    std::string c = canonical_name(name);
    for (const auto& p : places_) HIFES_REQUIRE(p.name != c, "place '" + c + "' is given twice");
    HIFES_REQUIRE(min.allFinite() && max.allFinite(), "place '" + c + "' has a non-finite bound");
    HIFES_REQUIRE((min.array() <= max.array()).all(), "place '" + c + "' has min > max");
    places_.push_back(PlaceType{std::move(c), min, max});
  }
  /// @brief The first place that contains @p p, or nullptr.
  [[nodiscard]] const PlaceType* place_containing(const Vector3& p) const {
    for (const auto& pl : places_) {
      if (pl.contains(p)) return &pl;
    }
    return nullptr;
  }

  /// @brief Inference parameters declared by the track (name -> value), sorted by name.
  [[nodiscard]] const std::map<std::string, double>& params() const noexcept { return params_; }
  /// @brief Sets a parameter. @throws InvalidArgument on an invalid name or a non-finite value.
  void set_param(const std::string& name, double value) {
    HIFES_REQUIRE(is_valid_name(name), "invalid parameter name '" + name.substr(0, 64) + "'");
    HIFES_REQUIRE(std::isfinite(value), "parameter '" + name + "' must be finite");
    params_[to_lower_name(name)] = value;
  }

  /// @brief The coordinate frame the positions are given in ("" when not declared).
  [[nodiscard]] const std::string& frame_name() const noexcept { return frame_; }
  /// @brief Names the coordinate frame of the positions ("": none). @throws InvalidArgument if @p name is not
  /// a valid name.
  void set_frame_name(const std::string& name) {
    HIFES_REQUIRE(name.empty() || is_valid_name(name), "invalid frame name '" + name.substr(0, 64) + "'");
    frame_ = name;
  }

  /// @brief True when any observation reports a visible fraction.
  [[nodiscard]] bool has_visible_fraction() const {
    return std::any_of(chunks_.begin(), chunks_.end(), [](const std::vector<ObservationType>& c) {
      return std::any_of(c.begin(), c.end(),
                         [](const ObservationType& o) { return o.visible_fraction.has_value(); });
    });
  }

  /// @brief Equal when every field is equal.
  friend bool operator==(const TrackSequence& a, const TrackSequence& b) {
    return a.names_ == b.names_ && a.times_ == b.times_ && a.chunks_ == b.chunks_ && a.places_ == b.places_ &&
           a.params_ == b.params_ && a.frame_ == b.frame_;
  }
  /// @brief Not operator==.
  friend bool operator!=(const TrackSequence& a, const TrackSequence& b) { return !(a == b); }

 private:
  void check_frame(std::size_t frame, const char* where) const {
    if (frame >= times_.size()) {
      detail::fail_precondition(where, "frame index " + std::to_string(frame) + " out of range (" +
                                           std::to_string(times_.size()) + " frames)");
    }
    if (frame < first_held_frame()) {
      detail::fail_precondition(where, "frame " + std::to_string(frame) +
                                           " was released (the observations held begin at frame " +
                                           std::to_string(first_held_frame()) + ")");
    }
  }

  ObservationType* mutable_row(std::size_t frame) noexcept {
    return chunks_[frame >> shift_].data() + (frame & ((std::size_t{1} << shift_) - 1)) * names_.size();
  }

  std::vector<std::string> names_;
  std::vector<Scalar> times_;
  // Frame-major, in chunks of 2^shift_ frames: frame n's object k is
  // chunks_[n >> shift_][(n mod 2^shift_) * object_count() + k] (row()). Every chunk but the last is full.
  std::vector<std::vector<ObservationType>> chunks_;
  unsigned shift_ = 0;
  std::size_t released_ = 0;  // chunks released (release_before())
  std::vector<PlaceType> places_;
  std::map<std::string, double> params_;
  std::string frame_;
};

/// @brief A track of doubles.
using TrackSequenced = TrackSequence<double>;
/// @brief A track of floats.
using TrackSequencef = TrackSequence<float>;

// The compiled mode (detail/extern_template.hpp).
HIFES_EXTERN_TEMPLATE(class TrackSequence<double>)

}  // namespace hifes
