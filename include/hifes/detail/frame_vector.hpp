// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief detail::FrameVector: a per-frame table indexed by frame number, whose oldest frames can
/// be released (an Observer on an endless stream keeps only the frames it may still read).

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <iterator>
#include <type_traits>
#include <utility>
#include <vector>

// Define HIFES_CHECK_FRAMES to abort on a read of a released frame (the tests do): the one
// invariant that makes releasing frames exact is that nothing reads them again.
#ifdef HIFES_CHECK_FRAMES
#define HIFES_FRAME_CHECK(cond) \
  do {                          \
    if (!(cond)) std::abort();  \
  } while (false)
#else
#define HIFES_FRAME_CHECK(cond) \
  do {                          \
  } while (false)
#endif

namespace hifes::detail {

/// A std::vector-like table of one value per frame. Frame numbers stay those of the stream:
/// after drop_before(f), the frames before first() = f are gone and frames f.. keep their
/// numbers. size() is one past the last frame; begin() is frame 0 (its iterators before first()
/// are not to be read).
template <typename T>
class FrameVector {
  template <bool Const>
  class basic_iterator {
    using owner = std::conditional_t<Const, const FrameVector, FrameVector>;

   public:
    using iterator_category = std::random_access_iterator_tag;
    using value_type = T;
    using difference_type = std::ptrdiff_t;
    using pointer = std::conditional_t<Const, const T*, T*>;
    using reference = std::conditional_t<Const, const T&, T&>;
    basic_iterator() = default;
    basic_iterator(owner* v, std::size_t i) noexcept : v_(v), i_(i) {}
    template <bool C = Const, typename = std::enable_if_t<C>>
    basic_iterator(const basic_iterator<false>& o) noexcept : v_(o.v_), i_(o.i_) {}  // NOLINT
    reference operator*() const noexcept { return (*v_)[i_]; }
    pointer operator->() const noexcept { return &(*v_)[i_]; }
    reference operator[](difference_type d) const noexcept { return (*v_)[at(d)]; }
    basic_iterator& operator++() noexcept { return ++i_, *this; }
    basic_iterator& operator--() noexcept { return --i_, *this; }
    basic_iterator operator++(int) noexcept { return {v_, i_++}; }
    basic_iterator operator--(int) noexcept { return {v_, i_--}; }
    basic_iterator& operator+=(difference_type d) noexcept { return i_ = at(d), *this; }
    basic_iterator& operator-=(difference_type d) noexcept { return i_ = at(-d), *this; }
    friend basic_iterator operator+(basic_iterator a, difference_type d) noexcept { return a += d; }
    friend basic_iterator operator+(difference_type d, basic_iterator a) noexcept { return a += d; }
    friend basic_iterator operator-(basic_iterator a, difference_type d) noexcept { return a -= d; }
    friend difference_type operator-(const basic_iterator& a, const basic_iterator& b) noexcept {
      return static_cast<difference_type>(a.i_) - static_cast<difference_type>(b.i_);
    }
    friend bool operator==(const basic_iterator& a, const basic_iterator& b) noexcept { return a.i_ == b.i_; }
    friend bool operator!=(const basic_iterator& a, const basic_iterator& b) noexcept { return a.i_ != b.i_; }
    friend bool operator<(const basic_iterator& a, const basic_iterator& b) noexcept { return a.i_ < b.i_; }
    friend bool operator>(const basic_iterator& a, const basic_iterator& b) noexcept { return a.i_ > b.i_; }
    friend bool operator<=(const basic_iterator& a, const basic_iterator& b) noexcept { return a.i_ <= b.i_; }
    friend bool operator>=(const basic_iterator& a, const basic_iterator& b) noexcept { return a.i_ >= b.i_; }

   private:
    friend class basic_iterator<true>;
    std::size_t at(difference_type d) const noexcept {
      return static_cast<std::size_t>(static_cast<difference_type>(i_) + d);
    }
    owner* v_ = nullptr;
    std::size_t i_ = 0;
  };

 public:
  using value_type = T;
  using size_type = std::size_t;
  using reference = T&;
  using const_reference = const T&;
  using iterator = basic_iterator<false>;
  using const_iterator = basic_iterator<true>;

  FrameVector() = default;
  /// @p n frames of T{}.
  explicit FrameVector(std::size_t n) : data_(n) {}
  /// @p n frames of @p v.
  FrameVector(std::size_t n, const T& v) : data_(n, v) {}
  /// Frames @p first .. @p n - 1 of @p v, those before released.
  FrameVector(std::size_t first, std::size_t n, const T& v)
      : data_(n > first ? n - first : 0, v), first_(first) {}

  /// One past the last frame.
  [[nodiscard]] std::size_t size() const noexcept { return first_ + data_.size(); }
  [[nodiscard]] bool empty() const noexcept { return size() == 0; }
  /// The first frame held: those before were released (drop_before()).
  [[nodiscard]] std::size_t first() const noexcept { return first_; }
  /// The frames held.
  [[nodiscard]] std::size_t held() const noexcept { return data_.size(); }
  [[nodiscard]] std::size_t capacity() const noexcept { return first_ + data_.capacity(); }
  void reserve(std::size_t n) {
    if (n > first_) data_.reserve(n - first_);
  }
  /// Room for the frames up to @p n: the frames held grown by a quarter, or to @p n.
  void reserve_held(std::size_t n) {
    if (n <= first_) return;
    const std::size_t h = n - first_;
    if (h > data_.capacity()) data_.reserve(std::max(h, data_.capacity() + data_.capacity() / 4));
  }
  /// Frames up to @p n (not fewer than first()).
  void resize(std::size_t n) { data_.resize(n > first_ ? n - first_ : 0); }
  void resize(std::size_t n, const T& v) { data_.resize(n > first_ ? n - first_ : 0, v); }
  /// @p n frames of @p v from frame 0 (the released ones back).
  void assign(std::size_t n, const T& v) {
    first_ = 0;
    data_.assign(n, v);
  }
  /// Frames @p first .. @p n - 1 of @p v, those before released.
  void assign(std::size_t first, std::size_t n, const T& v) {
    first_ = first;
    data_.assign(n > first ? n - first : 0, v);
  }
  void clear() noexcept {
    first_ = 0;
    data_.clear();
  }
  void push_back(const T& v) { data_.push_back(v); }
  void push_back(T&& v) { data_.push_back(std::move(v)); }
  template <typename... A>
  T& emplace_back(A&&... a) {
    return data_.emplace_back(std::forward<A>(a)...);
  }
  void pop_back() { data_.pop_back(); }
  void swap(FrameVector& o) noexcept {
    data_.swap(o.data_);
    std::swap(first_, o.first_);
  }

  [[nodiscard]] T& operator[](std::size_t n) noexcept {
    HIFES_FRAME_CHECK(n >= first_);
    return data_[n - first_];
  }
  [[nodiscard]] const T& operator[](std::size_t n) const noexcept {
    HIFES_FRAME_CHECK(n >= first_);
    return data_[n - first_];
  }
  [[nodiscard]] T& back() noexcept { return data_.back(); }
  [[nodiscard]] const T& back() const noexcept { return data_.back(); }
  /// The frames held, from first() on, contiguous.
  [[nodiscard]] T* data() noexcept { return data_.data(); }
  [[nodiscard]] const T* data() const noexcept { return data_.data(); }

  [[nodiscard]] iterator begin() noexcept { return {this, 0}; }
  [[nodiscard]] iterator end() noexcept { return {this, size()}; }
  [[nodiscard]] const_iterator begin() const noexcept { return {this, 0}; }
  [[nodiscard]] const_iterator end() const noexcept { return {this, size()}; }
  [[nodiscard]] const_iterator cbegin() const noexcept { return begin(); }
  [[nodiscard]] const_iterator cend() const noexcept { return end(); }

  /// Releases the frames before @p n (at most all): first() becomes min(n, size()), the others keep their
  /// numbers. Moves the frames held (O(held())); an endless stream calls it now and then.
  void drop_before(std::size_t n) {
    if (n <= first_) return;
    const std::size_t k = std::min(n - first_, data_.size());
    data_.erase(data_.begin(), data_.begin() + static_cast<std::ptrdiff_t>(k));
    first_ += k;
    if (data_.capacity() > 2 * data_.size() + 64) data_.shrink_to_fit();
  }

  friend bool operator==(const FrameVector& a, const FrameVector& b) {
    return a.first_ == b.first_ && a.data_ == b.data_;
  }
  friend bool operator!=(const FrameVector& a, const FrameVector& b) { return !(a == b); }

 private:
  std::vector<T> data_;
  std::size_t first_ = 0;
};

}  // namespace hifes::detail
