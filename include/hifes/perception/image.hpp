// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief RGB-D frames: color and depth images, pinhole intrinsics and the camera pose; their
/// checks; binary PPM (color) and 16-bit PGM (depth in millimetres) files; the camera file and
/// the frame directory (docs/perception.md).
///
/// Frames: the camera is the optical frame (z forward, x right, y down); `world_T_camera` maps
/// camera coordinates to the world. Pixel (u, v) has its centre at (u, v); a point at camera
/// coordinates (x, y, z) projects to (fx x / z + cx, fy y / z + cy). Depth is the z coordinate in
/// metres; 0 means no return. NaN, infinite and negative depths are refused, not read as "no
/// return": a driver that writes NaN for no return must map it to 0 first (see to_depth_image()).

#include <hifes/detail/extern_template.hpp>
#include <hifes/detail/text.hpp>
#include <hifes/errors.hpp>
#include <hifes/input.hpp>

#include <Eigen/Geometry>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace hifes::perception {

/// @brief One 8-bit RGB pixel.
struct Rgb {
  std::uint8_t r = 0;  ///< red
  std::uint8_t g = 0;  ///< green
  std::uint8_t b = 0;  ///< blue
  /// @brief Equal when every field is equal.
  friend bool operator==(Rgb x, Rgb y) { return x.r == y.r && x.g == y.g && x.b == y.b; }
  /// @brief Not operator==.
  friend bool operator!=(Rgb x, Rgb y) { return !(x == y); }
};

/// @brief The largest image accepted anywhere (pixels), so an absurd header is refused before
/// anything is allocated: 2^23, a 4K UHD frame (3840 x 2160) or 2896 x 2896. The tracker holds
/// about 25 bytes per pixel, so `hifes track --svg` of such a frame stays near 210 MiB.
inline constexpr std::size_t max_image_pixels = std::size_t{1} << 23;

/// @brief A row-major image of @p T.
template <typename T>
struct Image {
  int width = 0;        ///< pixels per row
  int height = 0;       ///< rows
  std::vector<T> data;  ///< width * height, row by row

  Image() = default;
  /// @throws InvalidArgument on a non-positive or absurd size.
  Image(int w, int h, T fill = T{}) : width(w), height(h) {
    HIFES_REQUIRE(
        w > 0 && h > 0 && static_cast<std::size_t>(w) * static_cast<std::size_t>(h) <= max_image_pixels,
        "image size " + std::to_string(w) + " x " + std::to_string(h) + " is not in 1.." +
            std::to_string(max_image_pixels) + " pixels");
    data.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), fill);
  }
  /// @brief width x height.
  [[nodiscard]] std::size_t size() const noexcept { return data.size(); }
  /// @brief The pixel at column @p u, row @p v (unchecked).
  [[nodiscard]] T& at(int u, int v) {
    return data[static_cast<std::size_t>(v) * static_cast<std::size_t>(width) + static_cast<std::size_t>(u)];
  }
  /// @brief The pixel at column @p u, row @p v (unchecked).
  [[nodiscard]] const T& at(int u, int v) const {
    return data[static_cast<std::size_t>(v) * static_cast<std::size_t>(width) + static_cast<std::size_t>(u)];
  }
};

/// @brief An 8-bit RGB image.
using ColorImage = Image<Rgb>;
using DepthImage = Image<float>;  ///< metres; 0 = no return

/// @brief Pinhole intrinsics (no distortion: rectify first).
struct Intrinsics {
  int width = 640;   ///< pixels per row
  int height = 480;  ///< rows
  double fx = 0;     ///< focal length in pixels along u
  double fy = 0;     ///< focal length in pixels along v
  double cx = 0;     ///< principal point, column
  double cy = 0;     ///< principal point, row

  /// @brief A camera of @p w x @p h pixels with horizontal field of view @p hfov_rad, square
  /// pixels and the principal point at the centre.
  [[nodiscard]] static Intrinsics from_fov(int w, int h, double hfov_rad) {
    HIFES_REQUIRE(std::isfinite(hfov_rad) && hfov_rad > 0.0 && hfov_rad < 3.1,
                  "horizontal field of view must be in (0, 3.1) rad");
    Intrinsics k;
    k.width = w, k.height = h;
    k.fx = k.fy = 0.5 * w / std::tan(0.5 * hfov_rad);
    k.cx = 0.5 * (w - 1), k.cy = 0.5 * (h - 1);
    k.check();
    return k;
  }
  /// @throws InvalidArgument naming the bad value: a non-positive or absurd size, a zero,
  /// negative or non-finite focal length, a non-finite principal point.
  void check() const {
    HIFES_REQUIRE(
        width > 0 && height > 0 &&
            static_cast<std::size_t>(width) * static_cast<std::size_t>(height) <= max_image_pixels,
        "intrinsics: image size " + std::to_string(width) + " x " + std::to_string(height) + " is not valid");
    HIFES_REQUIRE(
        std::isfinite(fx) && fx > 0.0,
        "intrinsics: focal length fx must be positive and finite, got " + ::hifes::detail::format_number(fx));
    HIFES_REQUIRE(
        std::isfinite(fy) && fy > 0.0,
        "intrinsics: focal length fy must be positive and finite, got " + ::hifes::detail::format_number(fy));
    HIFES_REQUIRE(std::isfinite(cx) && std::isfinite(cy), "intrinsics: the principal point must be finite");
  }
  /// @brief The camera-frame point at pixel (u, v) and depth z.
  [[nodiscard]] Eigen::Vector3d unproject(double u, double v, double z) const {
    return {(u - cx) * z / fx, (v - cy) * z / fy, z};
  }
  /// @brief The pixel of camera-frame point @p p (z > 0).
  [[nodiscard]] Eigen::Vector2d project(const Eigen::Vector3d& p) const {
    return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
  }
};

/// @brief Intrinsics and the pose of the optical frame in the world.
struct Camera {
  Intrinsics intrinsics;  ///< the pinhole model
  Eigen::Isometry3d world_T_camera =
      Eigen::Isometry3d::Identity();  ///< the camera's pose in the world (z forward, x right, y down)
  /// @throws InvalidArgument on bad intrinsics or a pose that is not finite and rigid.
  void check() const {
    intrinsics.check();
    const Eigen::Matrix3d R = world_T_camera.linear();
    HIFES_REQUIRE(world_T_camera.matrix().allFinite() &&
                      (R * R.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-6 &&
                      R.determinant() > 0.0,
                  "camera pose must be a finite rigid transform");
  }
};

/// @brief One RGB-D frame.
struct RgbdFrame {
  double time = 0.0;  ///< s
  ColorImage color;   ///< the colour image
  DepthImage depth;   ///< the depth image (m; 0 where nothing was measured)
  Camera camera;      ///< the camera that took both
};

/// @brief Checks that @p color and @p depth fit @p camera: same size as the intrinsics, every
/// depth finite and non-negative, focal lengths positive.
/// @throws InvalidArgument naming the fault (and the first bad pixel).
HIFES_INLINE void check_frame(const ColorImage& color, const DepthImage& depth, const Camera& camera)
#if HIFES_BODIES
{
  camera.check();
  const auto& k = camera.intrinsics;
  HIFES_REQUIRE(color.width == k.width && color.height == k.height &&
                    color.size() == static_cast<std::size_t>(k.width) * static_cast<std::size_t>(k.height),
                "color image is " + std::to_string(color.width) + " x " + std::to_string(color.height) +
                    ", the camera " + std::to_string(k.width) + " x " + std::to_string(k.height));
  HIFES_REQUIRE(depth.width == k.width && depth.height == k.height &&
                    depth.size() == static_cast<std::size_t>(k.width) * static_cast<std::size_t>(k.height),
                "depth image is " + std::to_string(depth.width) + " x " + std::to_string(depth.height) +
                    ", the camera " + std::to_string(k.width) + " x " + std::to_string(k.height));
  for (std::size_t i = 0; i < depth.size(); ++i) {
    const float z = depth.data[i];
    if (!(z >= 0.0f) || !std::isfinite(z)) {
      const auto u = static_cast<int>(i % static_cast<std::size_t>(depth.width)),
                 v = static_cast<int>(i / static_cast<std::size_t>(depth.width));
      ::hifes::detail::fail_precondition(
          "check_frame", "depth at pixel (" + std::to_string(u) + ", " + std::to_string(v) + ") is " +
                             (std::isnan(z) ? std::string("NaN") : ::hifes::detail::format_number(z)) +
                             ": depth must be finite and >= 0 (0 = no return)");
    }
  }
}
#else
    ;
#endif

/// @brief A depth image from a driver's float buffer where NaN or 0 means no return (as ROS's
/// 32FC1): NaN becomes 0; negative or infinite values are still refused by check_frame().
[[nodiscard]] HIFES_INLINE DepthImage to_depth_image(int width, int height, const float* metres)
#if HIFES_BODIES
{
  DepthImage d(width, height);
  for (std::size_t i = 0; i < d.size(); ++i) d.data[i] = std::isnan(metres[i]) ? 0.0f : metres[i];
  return d;
}
#else
    ;
#endif

namespace detail {

/// Writes @p bytes to the file at @p path, closed and checked.
/// @throws InvalidArgument "PATH: cannot write: REASON" (a missing folder, a full disk).
HIFES_INLINE void write_binary(const std::string& path, const std::string& bytes)
#if HIFES_BODIES
{
  std::ofstream out(path, std::ios::binary);
  if (!out) ::hifes::detail::fail_input(path + ": cannot write: " + std::strerror(errno));
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (out.fail())
    ::hifes::detail::fail_input(path + ": cannot write (the disk is full or the file was removed)");
}
#else
    ;
#endif

/// A Netpbm header: magic, width, height, maxval, then exactly one whitespace byte.
struct PnmHeader {
  int width = 0, height = 0, maxval = 0;
  std::size_t raster = 0;  ///< offset of the first raster byte
};

[[noreturn]] inline void pnm_fail(const std::string& source, std::size_t offset, const std::string& what) {
  ::hifes::detail::fail_parse(source, 1, offset + 1, what);
}

HIFES_INLINE PnmHeader parse_pnm_header(const std::string& b, const char* magic, const std::string& source)
#if HIFES_BODIES
{
  if (b.size() < 2 || b[0] != magic[0] || b[1] != magic[1])
    pnm_fail(source, 0,
             std::string("not a binary ") + (magic[1] == '6' ? "PPM (P6)" : "PGM (P5)") +
                 " file: it does not start with '" + magic + "'");
  std::size_t i = 2;
  const auto next_number = [&](const char* what, long max) -> long {
    // whitespace and '#' comments to the end of their line
    while (i < b.size()) {
      const char c = b[i];
      if (c == '#') {
        while (i < b.size() && b[i] != '\n') ++i;
      } else if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f') {
        ++i;
      } else {
        break;
      }
    }
    const std::size_t start = i;
    long v = 0;
    while (i < b.size() && b[i] >= '0' && b[i] <= '9') {
      v = v * 10 + (b[i] - '0');
      if (v > max) pnm_fail(source, start, std::string(what) + " is larger than " + std::to_string(max));
      ++i;
    }
    if (i == start) pnm_fail(source, start, std::string("expected the ") + what + " (a decimal number)");
    return v;
  };
  PnmHeader h;
  h.width = static_cast<int>(next_number("width", 1 << 20));
  h.height = static_cast<int>(next_number("height", 1 << 20));
  h.maxval = static_cast<int>(next_number("maxval", 65535));
  if (h.width == 0 || h.height == 0)
    pnm_fail(source, i,
             "image size " + std::to_string(h.width) + " x " + std::to_string(h.height) + " is empty");
  if (static_cast<std::size_t>(h.width) * static_cast<std::size_t>(h.height) > max_image_pixels)
    ::hifes::detail::fail_limit(source, 1, i + 1,
                                "expected an image of at most " + std::to_string(max_image_pixels) +
                                    " pixels, found " + std::to_string(h.width) + " x " +
                                    std::to_string(h.height));
  if (h.maxval == 0) pnm_fail(source, i, "maxval must be in 1..65535");
  if (i >= b.size() || !(b[i] == ' ' || b[i] == '\t' || b[i] == '\n' || b[i] == '\r'))
    pnm_fail(source, i, "expected one whitespace byte after maxval");
  h.raster = i + 1;
  return h;
}
#else
    ;
#endif

}  // namespace detail

/// @brief Parses a binary PPM (P6, maxval 1..255) held in @p bytes.
/// @throws ParseError with the byte offset (as line 1, column offset+1) of the fault.
[[nodiscard]] HIFES_INLINE ColorImage parse_ppm(const std::string& bytes, const std::string& source = "<ppm>")
#if HIFES_BODIES
{
  const auto h = detail::parse_pnm_header(bytes, "P6", source);
  if (h.maxval > 255)
    detail::pnm_fail(source, h.raster - 1,
                     "a color image must have maxval <= 255 (8-bit), got " + std::to_string(h.maxval));
  const std::size_t n = static_cast<std::size_t>(h.width) * static_cast<std::size_t>(h.height);
  if (bytes.size() - h.raster < 3 * n)
    detail::pnm_fail(source, bytes.size(),
                     "the raster is truncated: " + std::to_string(bytes.size() - h.raster) + " bytes for " +
                         std::to_string(3 * n) + " (" + std::to_string(h.width) + " x " +
                         std::to_string(h.height) + " x 3)");
  if (bytes.size() - h.raster > 3 * n)
    detail::pnm_fail(source, h.raster + 3 * n,
                     "expected the end of the file after the raster, found " +
                         std::to_string(bytes.size() - h.raster - 3 * n) + " more bytes");
  ColorImage img(h.width, h.height);
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + h.raster);
  const auto scale = [&](unsigned char c) {
    return h.maxval == 255 ? c
                           : static_cast<std::uint8_t>(std::min(255, (c * 255 + h.maxval / 2) / h.maxval));
  };
  for (std::size_t i = 0; i < n; ++i)
    img.data[i] = Rgb{scale(p[3 * i]), scale(p[3 * i + 1]), scale(p[3 * i + 2])};
  return img;
}
#else
    ;
#endif

/// @brief Parses a binary PGM (P5) of depth in millimetres (maxval up to 65535, big-endian
/// 16-bit samples when maxval > 255); 0 is no return.
/// @throws ParseError with the byte offset of the fault.
[[nodiscard]] HIFES_INLINE DepthImage parse_depth_pgm(const std::string& bytes,
                                                      const std::string& source = "<pgm>")
#if HIFES_BODIES
{
  const auto h = detail::parse_pnm_header(bytes, "P5", source);
  const std::size_t n = static_cast<std::size_t>(h.width) * static_cast<std::size_t>(h.height);
  const std::size_t bps = h.maxval > 255 ? 2 : 1;
  if (bytes.size() - h.raster < bps * n)
    detail::pnm_fail(source, bytes.size(),
                     "the raster is truncated: " + std::to_string(bytes.size() - h.raster) + " bytes for " +
                         std::to_string(bps * n));
  if (bytes.size() - h.raster > bps * n)
    detail::pnm_fail(source, h.raster + bps * n,
                     "expected the end of the file after the raster, found " +
                         std::to_string(bytes.size() - h.raster - bps * n) + " more bytes");
  DepthImage img(h.width, h.height);
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + h.raster);
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned mm = bps == 2 ? (static_cast<unsigned>(p[2 * i]) << 8 | p[2 * i + 1]) : p[i];
    if (mm > static_cast<unsigned>(h.maxval))
      detail::pnm_fail(source, h.raster + bps * i,
                       "sample " + std::to_string(mm) + " is above maxval " + std::to_string(h.maxval));
    img.data[i] = static_cast<float>(mm) * 0.001f;
  }
  return img;
}
#else
    ;
#endif

/// @brief The bytes of a binary PPM (P6, maxval 255).
[[nodiscard]] HIFES_INLINE std::string format_ppm(const ColorImage& img)
#if HIFES_BODIES
{
  std::string out = "P6\n" + std::to_string(img.width) + " " + std::to_string(img.height) + "\n255\n";
  const std::size_t head = out.size();
  out.resize(head + 3 * img.size());
  for (std::size_t i = 0; i < img.size(); ++i) {
    out[head + 3 * i] = static_cast<char>(img.data[i].r);
    out[head + 3 * i + 1] = static_cast<char>(img.data[i].g);
    out[head + 3 * i + 2] = static_cast<char>(img.data[i].b);
  }
  return out;
}
#else
    ;
#endif

/// @brief The bytes of a 16-bit binary PGM of @p depth in millimetres (rounded; 0 stays 0).
/// @throws InvalidArgument on a depth that is not finite, negative, or beyond 65.535 m.
[[nodiscard]] HIFES_INLINE std::string format_depth_pgm(const DepthImage& depth)
#if HIFES_BODIES
{
  std::string out = "P5\n" + std::to_string(depth.width) + " " + std::to_string(depth.height) + "\n65535\n";
  const std::size_t head = out.size();
  out.resize(head + 2 * depth.size());
  for (std::size_t i = 0; i < depth.size(); ++i) {
    const float z = depth.data[i];
    HIFES_REQUIRE(
        std::isfinite(z) && z >= 0.0f && z <= 65.535f,
        "depth " + ::hifes::detail::format_number(z) + " m cannot be written in millimetres (0..65535)");
    const auto mm = static_cast<unsigned>(std::lround(static_cast<double>(z) * 1000.0));
    out[head + 2 * i] = static_cast<char>((mm >> 8) & 0xff);
    out[head + 2 * i + 1] = static_cast<char>(mm & 0xff);
  }
  return out;
}
#else
    ;
#endif

namespace detail {
/// Reads a PNM file whole, after its header: an image over max_image_pixels is refused
/// (LimitError) from the first KiB, before its raster is read.
HIFES_INLINE std::string read_pnm(const std::string& path, const char* magic)
#if HIFES_BODIES
{
  std::ifstream in = open_input(path, input_limits::image);
  std::string head(1024, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  try {
    (void)parse_pnm_header(head, magic, path);
  } catch (const LimitError&) {
    throw;
  } catch (const ParseError&) {
    // A header longer than the first KiB (comments): the whole file gives the true answer.
  }
  std::ostringstream ss;
  ss << head << in.rdbuf();
  return ss.str();
}
#else
    ;
#endif
}  // namespace detail

/// @brief Reads a PPM file. @throws InvalidArgument / ParseError; LimitError over max_image_pixels.
[[nodiscard]] inline ColorImage read_ppm(const std::string& path) {
  return parse_ppm(detail::read_pnm(path, "P6"), path);
}
/// @brief Reads a 16-bit depth PGM file (millimetres). @throws InvalidArgument / ParseError.
[[nodiscard]] inline DepthImage read_depth_pgm(const std::string& path) {
  return parse_depth_pgm(detail::read_pnm(path, "P5"), path);
}
/// @brief Writes @p img as a binary PPM (P6). @throws InvalidArgument if it cannot be written.
inline void write_ppm(const std::string& path, const ColorImage& img) {
  detail::write_binary(path, format_ppm(img));
}
/// @brief Writes @p d as a 16-bit PGM in millimetres. @throws InvalidArgument if it cannot be written.
inline void write_depth_pgm(const std::string& path, const DepthImage& d) {
  detail::write_binary(path, format_depth_pgm(d));
}

// --- the camera file ------------------------------------------------------------------------

/// @brief The text of a camera file (docs/perception.md): intrinsics and world_T_camera.
[[nodiscard]] HIFES_INLINE std::string format_camera(const Camera& c)
#if HIFES_BODIES
{
  const auto& k = c.intrinsics;
  const Eigen::Quaterniond q(c.world_T_camera.linear());
  const Eigen::Vector3d t = c.world_T_camera.translation();
  using ::hifes::detail::format_number;
  std::string s =
      "# hifes camera 1\n# pinhole intrinsics (pixels) and the optical frame's pose in the world (z forward, "
      "x right, y down)\n";
  s += "width " + std::to_string(k.width) + "\nheight " + std::to_string(k.height) + "\n";
  s += "fx " + format_number(k.fx) + "\nfy " + format_number(k.fy) + "\ncx " + format_number(k.cx) + "\ncy " +
       format_number(k.cy) + "\n";
  s += "position " + format_number(t.x()) + " " + format_number(t.y()) + " " + format_number(t.z()) + "\n";
  s += "orientation " + format_number(q.w()) + " " + format_number(q.x()) + " " + format_number(q.y()) + " " +
       format_number(q.z()) + "  # quaternion w x y z\n";
  return s;
}
#else
    ;
#endif

namespace detail {
/// Numbers after a keyword on one line of a text file; errors name the line and column.
HIFES_INLINE std::vector<double> numbers(const std::vector<::hifes::detail::Field>& w, std::size_t first,
                                         std::size_t count, const std::string& source, std::size_t line)
#if HIFES_BODIES
{
  if (w.size() != first + count)
    ::hifes::detail::fail_parse(source, line, w.empty() ? 1 : w[0].column,
                                "'" + std::string(w[0].text) + "' takes " + std::to_string(count) +
                                    " number" + (count == 1 ? "" : "s") + ", found " +
                                    std::to_string(w.size() - first));
  std::vector<double> out;
  for (std::size_t i = first; i < w.size(); ++i) {
    const auto v = ::hifes::detail::parse_decimal(w[i].text);
    if (!v)
      ::hifes::detail::fail_parse(
          source, line, w[i].column,
          "expected a finite decimal number, found " + ::hifes::detail::quote(w[i].text));
    out.push_back(*v);
  }
  return out;
}
#else
    ;
#endif

/// Lines without comments ('#' to the end of the line) and blank lines, numbered from 1.
template <typename F>
void for_each_line(const std::string& text, F&& f) {
  std::size_t line = 0, pos = 0;
  while (pos <= text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    std::string_view l(text.data() + pos, end - pos);
    ++line;
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    const auto hash = l.find('#');
    if (hash != std::string_view::npos) l = l.substr(0, hash);
    const auto words = ::hifes::detail::split_words(l);
    if (!words.empty()) f(line, words);
    if (end == text.size()) break;
    pos = end + 1;
  }
}
}  // namespace detail

/// @brief Parses a camera file. Every key (width, height, fx, fy, cx, cy, position,
/// orientation) must appear exactly once; the orientation is normalised (it must not be zero).
/// @throws ParseError naming the line and column of the fault.
[[nodiscard]] HIFES_INLINE Camera parse_camera(const std::string& text,
                                               const std::string& source = "<camera>")
#if HIFES_BODIES
{
  Camera c;
  std::vector<std::string> seen;
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  std::size_t last = 0;
  detail::for_each_line(text, [&](std::size_t line, const std::vector<::hifes::detail::Field>& w) {
    last = line;
    const std::string key(w[0].text);
    for (const auto& s : seen)
      if (s == key) ::hifes::detail::fail_parse(source, line, w[0].column, "'" + key + "' is given twice");
    if (key == "width" || key == "height") {
      const auto v = detail::numbers(w, 1, 1, source, line)[0];
      if (v != std::floor(v) || v < 1 || v > 65536)
        ::hifes::detail::fail_parse(source, line, w[1].column, key + " must be a whole number in 1..65536");
      (key == "width" ? c.intrinsics.width : c.intrinsics.height) = static_cast<int>(v);
    } else if (key == "fx" || key == "fy") {
      const auto v = detail::numbers(w, 1, 1, source, line)[0];
      if (v <= 0)
        ::hifes::detail::fail_parse(
            source, line, w[1].column,
            "focal length " + key + " must be positive, got " + std::string(w[1].text));
      (key == "fx" ? c.intrinsics.fx : c.intrinsics.fy) = v;
    } else if (key == "cx" || key == "cy") {
      (key == "cx" ? c.intrinsics.cx : c.intrinsics.cy) = detail::numbers(w, 1, 1, source, line)[0];
    } else if (key == "position") {
      const auto v = detail::numbers(w, 1, 3, source, line);
      t = Eigen::Vector3d(v[0], v[1], v[2]);
    } else if (key == "orientation") {
      const auto v = detail::numbers(w, 1, 4, source, line);
      q = Eigen::Quaterniond(v[0], v[1], v[2], v[3]);
      if (std::abs(q.norm() - 1.0) > 1e-3)
        ::hifes::detail::fail_parse(source, line, w[1].column,
                                    "expected a unit quaternion (norm within 1e-3 of 1), found norm " +
                                        ::hifes::detail::format_number(q.norm()));
      q.normalize();  // the last digits of a written quaternion
    } else {
      ::hifes::detail::fail_parse(
          source, line, w[0].column,
          "unknown key '" + key + "' (expected width, height, fx, fy, cx, cy, position, orientation)");
    }
    seen.push_back(key);
  });
  for (const char* k : {"width", "height", "fx", "fy", "cx", "cy", "position", "orientation"}) {
    bool found = false;
    for (const auto& s : seen) found |= s == k;
    if (!found)
      ::hifes::detail::fail_parse(source, last + 1, 1, std::string("the camera file has no '") + k + "'");
  }
  c.world_T_camera = Eigen::Isometry3d::Identity();
  c.world_T_camera.linear() = q.toRotationMatrix();
  c.world_T_camera.translation() = t;
  return c;
}
#else
    ;
#endif

/// @brief Reads a camera file. @throws InvalidArgument / ParseError.
[[nodiscard]] inline Camera read_camera(const std::string& path) {
  return parse_camera(read_text_file(path, input_limits::frame_text), path);
}

}  // namespace hifes::perception
