// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The paper's object tracker (Sec. V-A): each object is found "by thresholding the color
/// and the size of the points from the RGB-D camera".
///
/// Per object and frame: the pixels whose HSV color lies in the object's ranges and that have a
/// depth are split into connected clusters (4-neighbours whose depths differ by at most
/// TrackerOptions::depth_jump), the largest cluster is kept (joined by the other pieces of its
/// colour while the union fits the gate's max_extent: a box's near wall and its inside are
/// pieces of one object, cut apart by a depth jump), and it is reported as recognized at
/// the world centroid of its points only if it passes the size gate: enough points, an extent (the
/// largest side of its world bounding box) inside the gate's range, and enough apparent area (the
/// sum over its pixels of z^2 / (fx fy): the area it shows to the camera, in m^2, the same at any
/// resolution). Anything else is a missed detection, never a guess: the tracker reports no position
/// for an object it cannot see (Sec. V-C: a missed detection is fine, a wrong position is not).
/// Two more refusals keep partly visible objects out, since the centroid of a part is not the
/// object's: a cluster cut by the image border, and one whose outline borders nearer surfaces
/// over more than TrackerOptions::max_occluded of its length.
///
/// The same thresholds apply to a colored point cloud (detect_points()): clusters are then
/// voxels of TrackerOptions::cluster_distance that touch (26-neighbours), joined as above, and the apparent
/// area is the occupied voxels times the voxel face (an estimate; the gate's area is ignored when 0).

#include <hifes/detail/extern_template.hpp>
#include <hifes/errors.hpp>
#include <hifes/perception/image.hpp>
#include <hifes/track/names.hpp>
#include <hifes/track/sequence.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

namespace hifes::perception {

/// @brief A box in HSV: hue in degrees [0, 360) (hue_min > hue_max wraps through 0, so red is
/// 340..20), saturation and value in [0, 1].
struct HsvRange {
  double hue_min = 0.0;    ///< lowest hue (degrees; hue_min > hue_max wraps through 0)
  double hue_max = 360.0;  ///< highest hue (degrees)
  double sat_min = 0.0;    ///< lowest saturation (0..1)
  double sat_max = 1.0;    ///< highest saturation (0..1)
  double val_min = 0.0;    ///< lowest value (0..1)
  double val_max = 1.0;    ///< highest value (0..1)

  /// @brief True when the colour (@p h degrees, @p s and @p v in 0..1) is in the range.
  [[nodiscard]] bool contains(float h, float s, float v) const noexcept {
    const bool hue = hue_min <= hue_max ? (h >= hue_min && h <= hue_max) : (h >= hue_min || h <= hue_max);
    return hue && s >= sat_min && s <= sat_max && v >= val_min && v <= val_max;
  }
  /// @throws InvalidArgument when a bound is not finite or outside its range, or the range is empty.
  void check(const std::string& who) const {
    const auto in = [](double x, double lo, double hi) { return std::isfinite(x) && x >= lo && x <= hi; };
    HIFES_REQUIRE(in(hue_min, 0, 360) && in(hue_max, 0, 360),
                  "color model of '" + who + "': hue bounds must be in [0, 360] degrees");
    HIFES_REQUIRE(in(sat_min, 0, 1) && in(sat_max, 0, 1) && in(val_min, 0, 1) && in(val_max, 0, 1),
                  "color model of '" + who + "': saturation and value bounds must be in [0, 1]");
    HIFES_REQUIRE(
        sat_min <= sat_max && val_min <= val_max,
        "color model of '" + who + "' is empty: saturation " + ::hifes::detail::format_number(sat_min) +
            ".." + ::hifes::detail::format_number(sat_max) + ", value " +
            ::hifes::detail::format_number(val_min) + ".." + ::hifes::detail::format_number(val_max));
  }
};

/// @brief The hue (degrees), saturation and value of an 8-bit color.
HIFES_INLINE void rgb_to_hsv(Rgb c, float& h, float& s, float& v) noexcept
#if HIFES_BODIES
{
  const int mx = std::max({c.r, c.g, c.b}), mn = std::min({c.r, c.g, c.b});
  const int d = mx - mn;
  v = static_cast<float>(mx) * (1.0f / 255.0f);
  s = mx == 0 ? 0.0f : static_cast<float>(d) / static_cast<float>(mx);
  if (d == 0) {
    h = 0.0f;
    return;
  }
  const float fd = static_cast<float>(d);
  float x;
  if (mx == c.r)
    x = static_cast<float>(c.g - c.b) / fd;
  else if (mx == c.g)
    x = 2.0f + static_cast<float>(c.b - c.r) / fd;
  else
    x = 4.0f + static_cast<float>(c.r - c.g) / fd;
  h = 60.0f * x;
  if (h < 0.0f) h += 360.0f;
}
#else
    ;
#endif

/// @brief The size gate of an object's cluster.
struct SizeGate {
  std::size_t min_points = 20;  ///< pixels (or cloud points) in the cluster
  double min_extent = 0.0;      ///< m, the largest side of the cluster's world bounding box
  double max_extent = 0.5;      ///< m
  double min_area = 0.0;        ///< m^2 shown to the camera (0: no area gate)
  /// @brief Throws InvalidArgument naming @p who if a bound is out of range (not finite, negative, or min
  /// above max).
  void check(const std::string& who) const {
    HIFES_REQUIRE(min_points >= 1, "size gate of '" + who + "': min_points must be at least 1");
    HIFES_REQUIRE(std::isfinite(min_extent) && std::isfinite(max_extent) && min_extent >= 0.0 &&
                      min_extent <= max_extent,
                  "size gate of '" + who + "': extents must be finite with 0 <= min <= max");
    HIFES_REQUIRE(std::isfinite(min_area) && min_area >= 0.0,
                  "size gate of '" + who + "': min_area must be finite and >= 0");
  }
};

/// @brief What the tracker looks for: a named object's color and size.
struct ObjectModel {
  std::string name;  ///< the object's name, as in the track
  HsvRange color;    ///< the colours its pixels have
  SizeGate size;     ///< the sizes its cluster may have
};

/// @brief Options of the tracker.
struct TrackerOptions {
  double depth_jump = 0.03;        ///< m: neighbouring pixels further apart in depth are not connected
  double cluster_distance = 0.02;  ///< m: voxel size of point-cloud clustering
  /// Refuse a cluster that touches the image border: the frame cuts it, so its centroid is not
  /// the object's.
  bool reject_border = true;
  /// Refuse a cluster when more than this share of its outline borders something nearer to the
  /// camera (by more than depth_jump): it is partly hidden, and the centroid of what shows is not
  /// the object's (a toy's top above the rim of the box it is in, a dish under a hand).
  double max_occluded = 0.3;
};

/// @brief Why an object was not reported.
enum class Rejection : std::uint8_t {
  None,
  NoPoints,
  TooFewPoints,
  TooSmall,
  TooLarge,
  TooLittleArea,
  AtBorder,
  Occluded
};

/// @brief The name of a Rejection as reports and JSON print it.
[[nodiscard]] HIFES_INLINE const char* to_string(Rejection r) noexcept
#if HIFES_BODIES
{
  switch (r) {
    case Rejection::None: return "recognized";
    case Rejection::NoPoints: return "no points of its color";
    case Rejection::TooFewPoints: return "too few points";
    case Rejection::TooSmall: return "extent below the gate";
    case Rejection::TooLarge: return "extent above the gate";
    case Rejection::TooLittleArea: return "too little area";
    case Rejection::AtBorder: return "cut by the image border";
    case Rejection::Occluded: return "partly hidden";
  }
  return "?";
}
#else
    ;
#endif

/// @brief One object in one frame: what the largest cluster of its color was, and the verdict.
struct Detection {
  bool recognized = false;              ///< the object was found
  Rejection why = Rejection::NoPoints;  ///< why not, when it was not
  Eigen::Vector3d position =
      Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());  ///< world centroid
  std::size_t points = 0;                                                   ///< in the largest cluster
  std::size_t color_points = 0;  ///< of the object's color in the whole frame
  double extent = 0.0;           ///< m
  double area = 0.0;             ///< m^2
  int u_min = -1;                ///< the cluster's leftmost column (images only)
  int v_min = -1;                ///< its top row
  int u_max = -1;                ///< its rightmost column
  int v_max = -1;                ///< its bottom row
  double occluded = 0.0;  ///< share of the cluster's outline that borders something nearer (images only)
};

/// @brief The tracker: a fixed list of object models, applied frame by frame.
class Tracker {
 public:
  /// @throws InvalidArgument on no models, a bad or duplicate name, an empty color model or a bad gate.
  explicit Tracker(std::vector<ObjectModel> models, TrackerOptions opt = {})
      : models_(std::move(models)), opt_(opt) {
    HIFES_REQUIRE(!models_.empty(), "the tracker needs at least one object model");
    HIFES_REQUIRE(models_.size() <= SequenceLimits::max_objects, "too many object models");
    HIFES_REQUIRE(std::isfinite(opt_.depth_jump) && opt_.depth_jump > 0.0, "depth_jump must be positive");
    HIFES_REQUIRE(std::isfinite(opt_.cluster_distance) && opt_.cluster_distance > 0.0,
                  "cluster_distance must be positive");
    HIFES_REQUIRE(std::isfinite(opt_.max_occluded) && opt_.max_occluded >= 0.0 && opt_.max_occluded <= 1.0,
                  "max_occluded must be in [0, 1]");
    for (auto& m : models_) {
      m.name = canonical_name(m.name);
      m.color.check(m.name);
      m.size.check(m.name);
    }
    for (std::size_t i = 0; i < models_.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        HIFES_REQUIRE(models_[i].name != models_[j].name,
                      "object '" + models_[i].name + "' is modelled twice");
  }

  /// @brief The object models, in order.
  [[nodiscard]] const std::vector<ObjectModel>& models() const noexcept { return models_; }
  /// @brief The object names, in the models' order.
  [[nodiscard]] std::vector<std::string> names() const {
    std::vector<std::string> n;
    for (const auto& m : models_) n.push_back(m.name);
    return n;
  }
  /// @brief An empty track sequence with one column per model.
  [[nodiscard]] TrackSequence<double> make_sequence() const { return TrackSequence<double>(names()); }

  /// @brief Detects every model in an RGB-D frame. @throws InvalidArgument on a bad frame
  /// (check_frame()).
  [[nodiscard]] std::vector<Detection> detect(const ColorImage& color, const DepthImage& depth,
                                              const Camera& camera) {
    check_frame(color, depth, camera);
    const auto& K = camera.intrinsics;
    const std::size_t n = color.size();
    const int W = K.width, H = K.height;
    hue_.resize(n), sat_.resize(n), val_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (depth.data[i] > 0.0f)
        rgb_to_hsv(color.data[i], hue_[i], sat_[i], val_[i]);
      else
        sat_[i] = -1.0f;  // no point here
    }
    const Eigen::Matrix3d R = camera.world_T_camera.linear();
    const Eigen::Vector3d t = camera.world_T_camera.translation();
    const double inv_fx = 1.0 / K.fx, inv_fy = 1.0 / K.fy, area_per = 1.0 / (K.fx * K.fy);
    const auto jump = static_cast<float>(opt_.depth_jump);
    std::vector<Detection> out(models_.size());
    mask_.resize(n);
    stack_.reserve(n);
    for (std::size_t m = 0; m < models_.size(); ++m) {
      const auto& col = models_[m].color;
      std::size_t total = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const bool in = sat_[i] >= 0.0f && col.contains(hue_[i], sat_[i], val_[i]);
        mask_[i] = in ? 1 : 0;
        total += in;
      }
      Detection& best = out[m];
      best.color_points = total;
      if (total == 0) continue;
      clusters_.clear();
      for (std::size_t seed = 0; seed < n; ++seed) {
        if (mask_[seed] != 1) continue;
        Cluster c;
        stack_.clear();
        stack_.push_back(static_cast<std::uint32_t>(seed));
        mask_[seed] = 2;
        while (!stack_.empty()) {
          const std::uint32_t i = stack_.back();
          stack_.pop_back();
          const int u = static_cast<int>(i % static_cast<std::uint32_t>(W)),
                    v = static_cast<int>(i / static_cast<std::uint32_t>(W));
          const double z = depth.data[i];
          const Eigen::Vector3d pc((u - K.cx) * z * inv_fx, (v - K.cy) * z * inv_fy, z);
          c.add(R * pc + t, z * z * area_per, u, v);
          const float zi = depth.data[i];
          const auto visit = [&](std::uint32_t j) {
            const float zj = depth.data[j];
            if (mask_[j] != 0) {  // its colour: the same cluster, or the object hiding part of itself
              if (mask_[j] == 1 && std::abs(zj - zi) <= jump) mask_[j] = 2, stack_.push_back(j);
              return;
            }
            ++c.outline;
            if (zj > 0.0f && zj < zi - jump) ++c.occluded;
          };
          if (u > 0) visit(i - 1);
          if (u + 1 < W) visit(i + 1);
          if (v > 0) visit(i - static_cast<std::uint32_t>(W));
          if (v + 1 < H) visit(i + static_cast<std::uint32_t>(W));
        }
        clusters_.push_back(c);
      }
      merge_largest(models_[m].size, clusters_).store(best);
      judge(models_[m].size, best, W, H);
    }
    return out;
  }

  /// @brief Detects every model in @p frame (its own camera).
  [[nodiscard]] std::vector<Detection> detect(const RgbdFrame& frame) {
    return detect(frame.color, frame.depth, frame.camera);
  }

  /// @brief Detects every model in a colored point cloud given in the world frame.
  /// @throws InvalidArgument when the sizes differ or a point is not finite (remove invalid
  /// points first).
  [[nodiscard]] std::vector<Detection> detect_points(const Eigen::Matrix3Xd& world_points,
                                                     const std::vector<Rgb>& colors) const {
    HIFES_REQUIRE(static_cast<std::size_t>(world_points.cols()) == colors.size(),
                  "point cloud has " + std::to_string(world_points.cols()) + " points and " +
                      std::to_string(colors.size()) + " colors");
    HIFES_REQUIRE(colors.size() <= max_image_pixels,
                  "point cloud has more than " + std::to_string(max_image_pixels) + " points");
    for (Eigen::Index i = 0; i < world_points.cols(); ++i)
      HIFES_REQUIRE(world_points.col(i).allFinite() && world_points.col(i).cwiseAbs().maxCoeff() < 1e6,
                    "point " + std::to_string(i) + " of the cloud is not finite (or beyond 1e6 m)");
    const double cell = opt_.cluster_distance;
    std::vector<Detection> out(models_.size());
    for (std::size_t m = 0; m < models_.size(); ++m) {
      std::vector<Eigen::Index> idx;
      for (Eigen::Index i = 0; i < world_points.cols(); ++i) {
        float h, s, v;
        rgb_to_hsv(colors[static_cast<std::size_t>(i)], h, s, v);
        if (models_[m].color.contains(h, s, v)) idx.push_back(i);
      }
      Detection& best = out[m];
      best.color_points = idx.size();
      if (idx.empty()) continue;
      // voxels and their points
      std::unordered_map<std::uint64_t, std::uint32_t> voxel_of;
      std::vector<std::uint32_t> point_voxel(idx.size());
      std::vector<std::array<std::int64_t, 3>> keys;
      const auto pack = [](std::int64_t x, std::int64_t y, std::int64_t z) {
        const auto f = [](std::int64_t a) { return static_cast<std::uint64_t>(a + (1 << 20)) & 0x1fffffu; };
        return f(x) << 42 | f(y) << 21 | f(z);
      };
      for (std::size_t p = 0; p < idx.size(); ++p) {
        const Eigen::Vector3d q = world_points.col(idx[p]) / cell;
        const std::array<std::int64_t, 3> k{static_cast<std::int64_t>(std::floor(q.x())),
                                            static_cast<std::int64_t>(std::floor(q.y())),
                                            static_cast<std::int64_t>(std::floor(q.z()))};
        const auto [it, fresh] =
            voxel_of.emplace(pack(k[0], k[1], k[2]), static_cast<std::uint32_t>(keys.size()));
        if (fresh) keys.push_back(k);
        point_voxel[p] = it->second;
      }
      // union-find over touching voxels
      std::vector<std::uint32_t> parent(keys.size());
      for (std::uint32_t i = 0; i < parent.size(); ++i) parent[i] = i;
      const auto root = [&](std::uint32_t a) {
        while (parent[a] != a) a = parent[a] = parent[parent[a]];
        return a;
      };
      for (std::uint32_t a = 0; a < keys.size(); ++a)
        for (int dx = -1; dx <= 1; ++dx)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dz = -1; dz <= 1; ++dz) {
              const auto it = voxel_of.find(pack(keys[a][0] + dx, keys[a][1] + dy, keys[a][2] + dz));
              if (it != voxel_of.end()) {
                const auto ra = root(a), rb = root(it->second);
                if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
              }
            }
      std::vector<std::size_t> voxels(keys.size(), 0);
      for (std::uint32_t a = 0; a < keys.size(); ++a) ++voxels[root(a)];
      std::vector<Cluster> cs;
      std::vector<std::size_t> slot(keys.size(), std::numeric_limits<std::size_t>::max());
      for (std::size_t p = 0; p < idx.size(); ++p) {
        const auto r = root(point_voxel[p]);
        if (slot[r] == std::numeric_limits<std::size_t>::max()) {
          slot[r] = cs.size();
          cs.emplace_back();
          cs.back().area = static_cast<double>(voxels[r]) * cell * cell;
        }
        cs[slot[r]].add(world_points.col(idx[p]), 0.0, -1, -1);
      }
      merge_largest(models_[m].size, cs).store(best);
      judge(models_[m].size, best, 0, 0);
    }
    return out;
  }

  /// @brief Appends one frame at @p time to @p seq (made by make_sequence()): recognized objects
  /// at their positions, the others unseen. @throws InvalidArgument as TrackSequence::append_frame.
  void append(TrackSequence<double>& seq, double time, const std::vector<Detection>& d) const {
    HIFES_REQUIRE(d.size() == models_.size() && seq.object_count() == models_.size(),
                  "append: " + std::to_string(d.size()) + " detections for " +
                      std::to_string(models_.size()) + " models");
    std::vector<Observation<double>> obs(d.size(), Observation<double>::unseen());
    for (std::size_t k = 0; k < d.size(); ++k)
      if (d[k].recognized) obs[k] = Observation<double>::seen((1e4 * d[k].position).array().round() / 1e4);
    seq.append_frame(time, obs);
  }

 private:
  struct Cluster {
    std::size_t count = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d hi = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
    double area = 0.0;
    std::size_t outline = 0, occluded = 0;
    int u0 = std::numeric_limits<int>::max(), v0 = std::numeric_limits<int>::max(), u1 = -1, v1 = -1;
    void add(const Eigen::Vector3d& p, double a, int u, int v) {
      ++count, sum += p, area += a;
      lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
      u0 = std::min(u0, u), v0 = std::min(v0, v), u1 = std::max(u1, u), v1 = std::max(v1, v);
    }
    void merge(const Cluster& o) {
      count += o.count, sum += o.sum, area += o.area, outline += o.outline, occluded += o.occluded;
      lo = lo.cwiseMin(o.lo), hi = hi.cwiseMax(o.hi);
      u0 = std::min(u0, o.u0), v0 = std::min(v0, o.v0), u1 = std::max(u1, o.u1), v1 = std::max(v1, o.v1);
    }
    void store(Detection& d) const {
      if (count == 0) return;
      d.points = count;
      d.position = sum / static_cast<double>(count);
      d.extent = (hi - lo).maxCoeff();
      d.area = area;
      d.u_min = u0, d.v_min = v0, d.u_max = u1, d.v_max = v1;
      d.occluded = outline > 0 ? static_cast<double>(occluded) / static_cast<double>(outline) : 0.0;
    }
  };

  /// The largest cluster, joined by the other clusters of its colour (largest first) while the
  /// union still fits the gate's max_extent: an object that hides part of itself (the near wall
  /// of a box in front of its inside) falls apart into pieces at depth jumps.
  static Cluster merge_largest(const SizeGate& g, std::vector<Cluster>& cs) {
    if (cs.empty()) return Cluster{};
    std::sort(cs.begin(), cs.end(), [](const Cluster& a, const Cluster& b) { return a.count > b.count; });
    Cluster u = cs.front();
    for (std::size_t i = 1; i < cs.size(); ++i) {
      const Eigen::Vector3d lo = u.lo.cwiseMin(cs[i].lo), hi = u.hi.cwiseMax(cs[i].hi);
      if ((hi - lo).maxCoeff() <= g.max_extent) u.merge(cs[i]);
    }
    return u;
  }

  /// The verdict on a cluster: the size gate, then the refusals of parts (the border check only
  /// for an image of @p width x @p height; a cloud passes 0 x 0).
  void judge(const SizeGate& g, Detection& d, int width, int height) const {
    const bool at_border = opt_.reject_border && width > 0 &&
                           (d.u_min == 0 || d.v_min == 0 || d.u_max == width - 1 || d.v_max == height - 1);
    d.recognized = false;
    if (d.points == 0)
      d.why = Rejection::NoPoints;
    else if (d.points < g.min_points)
      d.why = Rejection::TooFewPoints;
    else if (d.extent < g.min_extent)
      d.why = Rejection::TooSmall;
    else if (d.extent > g.max_extent)
      d.why = Rejection::TooLarge;
    else if (d.area < g.min_area)
      d.why = Rejection::TooLittleArea;
    else if (at_border)
      d.why = Rejection::AtBorder;
    else if (d.occluded > opt_.max_occluded)
      d.why = Rejection::Occluded;
    else
      d.recognized = true, d.why = Rejection::None;
    if (!d.recognized) d.position.setConstant(std::numeric_limits<double>::quiet_NaN());
  }

  std::vector<ObjectModel> models_;
  TrackerOptions opt_;
  std::vector<float> hue_, sat_, val_;
  std::vector<std::uint8_t> mask_;
  std::vector<std::uint32_t> stack_;
  std::vector<Cluster> clusters_;
};

}  // namespace hifes::perception
