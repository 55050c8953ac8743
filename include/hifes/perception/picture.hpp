// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Pictures of frames: a PNG encoder (fixed-code deflate, no zlib) and an SVG of a colour
/// frame with the tracker's detections drawn over it (docs/perception.md shows one).

#include <hifes/detail/extern_template.hpp>
#include <hifes/input.hpp>
#include <hifes/perception/frame_dir.hpp>
#include <hifes/perception/image.hpp>
#include <hifes/perception/tracker.hpp>

#include <array>
#include <cstdint>
#include <cstdlib>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

namespace hifes::perception {

namespace detail {

/// Deflate (RFC 1951) with the fixed Huffman codes and greedy LZ77 matching over a 32 KiB window
/// (hash chains of 3-byte prefixes): small, dependency-free, and plenty for rendered frames.
HIFES_INLINE std::string deflate_fixed(const std::string& in)
#if HIFES_BODIES
{
  // Over 80 lines: the bit writer, the RFC's length and distance tables and the matcher share
  // the output state; the tables are data, not steps.
  std::string out;
  std::uint32_t acc = 0;
  int nbits = 0;
  const auto put = [&](std::uint32_t v, int n) {  // LSB first
    acc |= v << nbits;
    nbits += n;
    while (nbits >= 8) out.push_back(static_cast<char>(acc & 0xff)), acc >>= 8, nbits -= 8;
  };
  const auto put_rev = [&](std::uint32_t code, int n) {  // Huffman codes go MSB first
    std::uint32_t r = 0;
    for (int i = 0; i < n; ++i) r |= ((code >> i) & 1u) << (n - 1 - i);
    put(r, n);
  };
  const auto literal = [&](unsigned v) {
    if (v < 144)
      put_rev(0x30 + v, 8);
    else if (v < 256)
      put_rev(0x190 + v - 144, 9);
    else if (v < 280)
      put_rev(v - 256, 7);
    else
      put_rev(0xc0 + v - 280, 8);
  };
  static const unsigned len_base[29] = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                                        31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
  static const int len_extra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                    2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
  static const unsigned dist_base[30] = {1,    2,    3,    4,    5,    7,    9,    13,    17,    25,
                                         33,   49,   65,   97,   129,  193,  257,  385,   513,   769,
                                         1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
  static const int dist_extra[30] = {0, 0, 0, 0, 1, 1, 2, 2,  3,  3,  4,  4,  5,  5,  6,
                                     6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};
  put(1, 1);  // final block
  put(1, 2);  // fixed Huffman
  constexpr std::size_t window = 32768, max_len = 258, hash_size = 1 << 15;
  // prev is a ring over the window (as zlib's): an entry is overwritten only by a position a
  // whole window later, when the one it held is out of reach.
  std::vector<std::int64_t> head(hash_size, -1), prev(window, -1);
  const auto* d = reinterpret_cast<const unsigned char*>(in.data());
  const auto hash = [&](std::size_t i) {
    return static_cast<std::size_t>((d[i] << 10) ^ (d[i + 1] << 5) ^ d[i + 2]) & (hash_size - 1);
  };
  const auto insert = [&](std::size_t i) {
    if (i + 2 >= in.size()) return;
    const auto h = hash(i);
    prev[i & (window - 1)] = head[h];
    head[h] = static_cast<std::int64_t>(i);
  };
  std::size_t i = 0;
  while (i < in.size()) {
    std::size_t best_len = 0, best_dist = 0;
    if (i + 2 < in.size()) {
      std::int64_t c = head[hash(i)];
      for (int chain = 0; c >= 0 && chain < 48;
           ++chain, c = prev[static_cast<std::size_t>(c) & (window - 1)]) {
        const auto j = static_cast<std::size_t>(c);
        if (j >= i || i - j > window) break;
        std::size_t l = 0;
        while (l < max_len && i + l < in.size() && d[j + l] == d[i + l]) ++l;
        if (l > best_len) best_len = l, best_dist = i - j;
        if (l == max_len) break;
      }
    }
    if (best_len >= 3) {
      int lc = 28;
      while (len_base[lc] > best_len) --lc;
      literal(257 + static_cast<unsigned>(lc));
      put(static_cast<std::uint32_t>(best_len - len_base[lc]), len_extra[lc]);
      int dc = 29;
      while (dist_base[dc] > best_dist) --dc;
      put_rev(static_cast<std::uint32_t>(dc), 5);
      put(static_cast<std::uint32_t>(best_dist - dist_base[dc]), dist_extra[dc]);
      for (std::size_t k = 0; k < best_len; ++k) insert(i + k);
      i += best_len;
    } else {
      literal(d[i]);
      insert(i);
      ++i;
    }
  }
  literal(256);  // end of block
  if (nbits > 0) out.push_back(static_cast<char>(acc & 0xff));
  return out;
}
#else
    ;
#endif

}  // namespace detail

/// @brief The bytes of a PNG of @p img (8-bit RGB; per row the None, Sub or Up filter with the
/// smallest sum, then deflate with fixed codes: no zlib needed).
[[nodiscard]] HIFES_INLINE std::string format_png(const ColorImage& img)
#if HIFES_BODIES
{
  static const auto crc_table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xedb88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  const auto be32 = [](std::string& s, std::uint32_t v) {
    for (int sh = 24; sh >= 0; sh -= 8) s.push_back(static_cast<char>((v >> sh) & 0xff));
  };
  std::string out("\x89PNG\r\n\x1a\n", 8);
  const auto chunk = [&](const char* type, const std::string& data) {
    be32(out, static_cast<std::uint32_t>(data.size()));
    const std::string body = std::string(type, 4) + data;
    out += body;
    std::uint32_t c = 0xffffffffu;
    for (char ch : body) c = crc_table[(c ^ static_cast<unsigned char>(ch)) & 0xff] ^ (c >> 8);
    be32(out, c ^ 0xffffffffu);
  };
  std::string ihdr;
  be32(ihdr, static_cast<std::uint32_t>(img.width));
  be32(ihdr, static_cast<std::uint32_t>(img.height));
  ihdr += std::string("\x08\x02\x00\x00\x00", 5);
  chunk("IHDR", ihdr);
  const std::size_t stride = 3 * static_cast<std::size_t>(img.width);
  std::string raw;
  raw.reserve((stride + 1) * static_cast<std::size_t>(img.height));
  std::vector<unsigned char> row(stride), above(stride, 0), cand[3];
  for (auto& c : cand) c.resize(stride);
  for (int v = 0; v < img.height; ++v) {
    for (int u = 0; u < img.width; ++u) {
      const Rgb c = img.at(u, v);
      const auto k = 3 * static_cast<std::size_t>(u);
      row[k] = c.r, row[k + 1] = c.g, row[k + 2] = c.b;
    }
    int best = 0;
    long best_sum = -1;
    for (int f = 0; f < 3; ++f) {  // 0 None, 1 Sub, 2 Up
      long sum = 0;
      for (std::size_t k = 0; k < stride; ++k) {
        const unsigned char pred = f == 0 ? 0 : f == 1 ? (k >= 3 ? row[k - 3] : 0) : above[k];
        cand[f][k] = static_cast<unsigned char>(row[k] - pred);
        sum += std::abs(static_cast<int>(static_cast<signed char>(cand[f][k])));
      }
      if (best_sum < 0 || sum < best_sum) best_sum = sum, best = f;
    }
    raw.push_back(static_cast<char>(best));
    raw.append(reinterpret_cast<const char*>(cand[best].data()), stride);
    above = row;
  }
  std::string z("\x78\x01", 2);  // zlib header
  z += detail::deflate_fixed(raw);
  std::uint32_t a = 1, b = 0;
  for (char ch : raw) a = (a + static_cast<unsigned char>(ch)) % 65521u, b = (b + a) % 65521u;
  be32(z, b << 16 | a);
  chunk("IDAT", z);
  chunk("IEND", "");
  return out;
}
#else
    ;
#endif

/// @brief Base64 of @p bytes (RFC 4648, padded).
[[nodiscard]] HIFES_INLINE std::string base64(const std::string& bytes)
#if HIFES_BODIES
{
  static const char* const abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const auto b0 = static_cast<unsigned char>(bytes[i]);
    const auto b1 = i + 1 < bytes.size() ? static_cast<unsigned char>(bytes[i + 1]) : 0u;
    const auto b2 = i + 2 < bytes.size() ? static_cast<unsigned char>(bytes[i + 2]) : 0u;
    const std::uint32_t v = static_cast<std::uint32_t>(b0) << 16 | static_cast<std::uint32_t>(b1) << 8 | b2;
    out += abc[(v >> 18) & 63];
    out += abc[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? abc[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? abc[v & 63] : '=';
  }
  return out;
}
#else
    ;
#endif

/// @brief Writes the base64 of @p bytes (RFC 4648, padded) to @p out, 48 KiB at a time.
HIFES_INLINE void write_base64(std::ostream& out, const std::string& bytes)
#if HIFES_BODIES
{
  constexpr std::size_t piece = 3 * 16384;
  for (std::size_t at = 0; at < bytes.size(); at += piece) out << base64(bytes.substr(at, piece));
}
#else
    ;
#endif

/// @brief An SVG of @p frame's colour image with each model's largest cluster boxed: a solid box,
/// a cross at the centroid's pixel and "name (x, y, z)" for a recognized object; a dashed box
/// and the reason for one the gate refused.
///
/// Written to @p os as it is made: the frame's PNG is held once, its base64 never whole.
HIFES_INLINE void write_detections_svg(std::ostream& os, const RgbdFrame& frame,
                                       const std::vector<Detection>& d,
                                       const std::vector<ObjectModel>& models)
#if HIFES_BODIES
{
  HIFES_REQUIRE(d.size() == models.size(), "detections_svg: one detection per model");
  const int W = frame.color.width, H = frame.color.height;
  const int legend = 16 * static_cast<int>(models.size()) + 10;
  os << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H + legend
     << "\" font-family=\"sans-serif\" font-size=\"11\">\n";
  os << "<image width=\"" << W << "\" height=\"" << H << "\" href=\"data:image/png;base64,";
  write_base64(os, format_png(frame.color));
  os << "\"/>\n";
  std::string s;
  s += "<rect y=\"" + std::to_string(H) + "\" width=\"" + std::to_string(W) + "\" height=\"" +
       std::to_string(legend) + "\" fill=\"white\"/>\n";
  const auto fmt = [](double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3f", x);
    return std::string(b);
  };
  for (std::size_t k = 0; k < d.size(); ++k) {
    const auto& x = d[k];
    const std::string y = std::to_string(H + 14 + 16 * static_cast<int>(k));
    std::string line = models[k].name + ": ";
    if (x.u_min >= 0) {
      const int bw = x.u_max - x.u_min + 1, bh = x.v_max - x.v_min + 1;
      s += "<rect x=\"" + std::to_string(x.u_min) + "\" y=\"" + std::to_string(x.v_min) + "\" width=\"" +
           std::to_string(bw) + "\" height=\"" + std::to_string(bh) + "\" fill=\"none\" stroke=\"" +
           (x.recognized ? "#00e5ff" : "#ff4040") + "\" stroke-width=\"1.5\"" +
           (x.recognized ? "" : " stroke-dasharray=\"4 3\"") + "/>\n";
      // labels alternate above and below their boxes, so neighbours do not overlap
      const int ly = k % 2 == 0 ? std::max(10, x.v_min - 3) : std::min(H - 3, x.v_max + 12);
      s += "<text x=\"" + std::to_string(x.u_min) + "\" y=\"" + std::to_string(ly) +
           "\" fill=\"white\" stroke=\"black\" stroke-width=\"0.3\">" + models[k].name + "</text>\n";
    }
    if (x.recognized) {
      const Eigen::Vector3d pc = frame.camera.world_T_camera.inverse() * x.position;
      if (pc.z() > 0) {
        const Eigen::Vector2d px = frame.camera.intrinsics.project(pc);
        s += "<path d=\"M" + fmt(px.x() - 4) + " " + fmt(px.y()) + "h8M" + fmt(px.x()) + " " +
             fmt(px.y() - 4) + "v8\" stroke=\"#00e5ff\" stroke-width=\"1.5\"/>\n";
      }
      line += "recognized at (" + fmt(x.position.x()) + ", " + fmt(x.position.y()) + ", " +
              fmt(x.position.z()) + ") m, " + std::to_string(x.points) + " points";
    } else {
      line += std::string("not reported: ") + to_string(x.why) +
              (x.points > 0 ? " (" + std::to_string(x.points) + " points)" : "");
    }
    s += "<text x=\"6\" y=\"" + y + "\">" + line + "</text>\n";
  }
  s += "</svg>\n";
  os << s;
}
#else
    ;
#endif

/// @brief The SVG of write_detections_svg() as a string.
[[nodiscard]] HIFES_INLINE std::string detections_svg(const RgbdFrame& frame, const std::vector<Detection>& d,
                                                      const std::vector<ObjectModel>& models)
#if HIFES_BODIES
{
  std::ostringstream os;
  write_detections_svg(os, frame, d, models);
  return os.str();
}
#else
    ;
#endif

/// @brief Writes to @p path the SVG of the tracker's detections in frame @p index of @p dir
/// (write_detections_svg()): what `hifes track --svg` shows. The tracker's per-pixel buffers
/// are freed before the picture is written.
/// @throws InvalidArgument when @p index is not below the frames listed, or @p path cannot be
///         written; what FrameDirectory::load() throws for a bad image.
HIFES_INLINE void write_frame_detections_svg(const std::string& path, const FrameDirectory& dir,
                                             std::size_t index)
#if HIFES_BODIES
{
  HIFES_REQUIRE(index < dir.frames.size(), "expected a frame index below " +
                                               std::to_string(dir.frames.size()) +
                                               " (the frames listed), got " + std::to_string(index));
  const auto f = dir.load(index);
  std::vector<Detection> found;
  {
    Tracker tracker(dir.objects.models);
    found = tracker.detect(f);
  }
  ::hifes::write_file(path,
                      [&](std::ostream& os) { write_detections_svg(os, f, found, dir.objects.models); });
}
#else
    ;
#endif

}  // namespace hifes::perception
