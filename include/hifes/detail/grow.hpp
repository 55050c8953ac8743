// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief detail::grow(): a per-frame table that grows by a quarter, not by doubling.

#include <hifes/detail/frame_vector.hpp>

#include <algorithm>
#include <cstddef>

namespace hifes::detail {
// The tables an Observer extends frame by frame (one per object: positions, occluders, estimate
// slots, timelines, the gate's masks) grow by a quarter of their capacity rather than double:
// hundreds of tables doubling leave the allocator holes each smaller than the next request, and
// glibc keeps them (the hour at 100 objects, online: 1.04 GiB at the peak with std::vector's
// doubling, 0.92 GiB with this; a table is copied about four times more over its life, in
// memcpy: no frame's cost shows it). A table sized once (observe() on a whole track) is sized
// exactly, as before.

/// Reserves room for @p n elements in @p v: its capacity grown by a quarter, or to @p n.
template <typename Vector>
void reserve_for(Vector& v, std::size_t n) {
  if (n > v.capacity()) v.reserve(std::max(n, v.capacity() + v.capacity() / 4));
}
/// reserve_for() of a table whose first frames may be released: grown by a quarter of what it
/// holds (not of its frame numbers, which grow with the stream).
template <typename T>
void reserve_for(FrameVector<T>& v, std::size_t n) {
  v.reserve_held(n);
}
/// v.resize(n) with the capacity grown by reserve_for().
template <typename Vector>
void grow(Vector& v, std::size_t n) {
  reserve_for(v, n);
  v.resize(n);
}
/// v.resize(n, fill) with the capacity grown by reserve_for().
template <typename Vector>
void grow(Vector& v, std::size_t n, const typename Vector::value_type& fill) {
  reserve_for(v, n);
  v.resize(n, fill);
}
}  // namespace hifes::detail
