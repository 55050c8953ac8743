// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Pictures of frames: a PNG encoder (stored blocks, no zlib) and an SVG of a colour
/// frame with the tracker's detections drawn over it (docs/perception.md shows one).

#include <hifes/perception/image.hpp>
#include <hifes/perception/tracker.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace hifes::perception {

/// @brief The bytes of a PNG of @p img (8-bit RGB, stored without compression: no zlib needed).
[[nodiscard]] inline std::string format_png(const ColorImage& img) {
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
  std::string raw;
  raw.reserve(img.size() * 3 + static_cast<std::size_t>(img.height));
  for (int v = 0; v < img.height; ++v) {
    raw.push_back('\0');  // filter: none
    for (int u = 0; u < img.width; ++u) {
      const Rgb c = img.at(u, v);
      raw.push_back(static_cast<char>(c.r)), raw.push_back(static_cast<char>(c.g)), raw.push_back(static_cast<char>(c.b));
    }
  }
  std::string z("\x78\x01", 2);  // zlib header, stored blocks follow
  for (std::size_t pos = 0; pos < raw.size() || pos == 0;) {
    const std::size_t len = std::min<std::size_t>(65535, raw.size() - pos);
    const bool last = pos + len >= raw.size();
    z.push_back(last ? '\x01' : '\x00');
    z.push_back(static_cast<char>(len & 0xff)), z.push_back(static_cast<char>(len >> 8));
    z.push_back(static_cast<char>(~len & 0xff)), z.push_back(static_cast<char>((~len >> 8) & 0xff));
    z.append(raw, pos, len);
    pos += len;
    if (last) break;
  }
  std::uint32_t a = 1, b = 0;
  for (char ch : raw) a = (a + static_cast<unsigned char>(ch)) % 65521u, b = (b + a) % 65521u;
  be32(z, b << 16 | a);
  chunk("IDAT", z);
  chunk("IEND", "");
  return out;
}

/// @brief Base64 of @p bytes (RFC 4648, padded).
[[nodiscard]] inline std::string base64(const std::string& bytes) {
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

/// @brief An SVG of @p frame's colour image with each model's largest cluster boxed: a solid box,
/// a cross at the centroid's pixel and "name (x, y, z)" for a recognized object; a dashed box
/// and the reason for one the gate refused.
[[nodiscard]] inline std::string detections_svg(const RgbdFrame& frame, const std::vector<Detection>& d, const std::vector<ObjectModel>& models) {
  HIFES_REQUIRE(d.size() == models.size(), "detections_svg: one detection per model");
  const int W = frame.color.width, H = frame.color.height;
  const int legend = 16 * static_cast<int>(models.size()) + 10;
  std::string s = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(W) + "\" height=\"" + std::to_string(H + legend) +
                  "\" font-family=\"sans-serif\" font-size=\"11\">\n";
  s += "<image width=\"" + std::to_string(W) + "\" height=\"" + std::to_string(H) + "\" href=\"data:image/png;base64," +
       base64(format_png(frame.color)) + "\"/>\n";
  s += "<rect y=\"" + std::to_string(H) + "\" width=\"" + std::to_string(W) + "\" height=\"" + std::to_string(legend) + "\" fill=\"white\"/>\n";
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
      s += "<rect x=\"" + std::to_string(x.u_min) + "\" y=\"" + std::to_string(x.v_min) + "\" width=\"" + std::to_string(bw) + "\" height=\"" +
           std::to_string(bh) + "\" fill=\"none\" stroke=\"" + (x.recognized ? "#00e5ff" : "#ff4040") + "\" stroke-width=\"1.5\"" +
           (x.recognized ? "" : " stroke-dasharray=\"4 3\"") + "/>\n";
      s += "<text x=\"" + std::to_string(x.u_min) + "\" y=\"" + std::to_string(std::max(10, x.v_min - 3)) + "\" fill=\"white\" stroke=\"black\" stroke-width=\"0.3\">" +
           models[k].name + "</text>\n";
    }
    if (x.recognized) {
      const Eigen::Vector3d pc = frame.camera.world_T_camera.inverse() * x.position;
      if (pc.z() > 0) {
        const Eigen::Vector2d px = frame.camera.intrinsics.project(pc);
        s += "<path d=\"M" + fmt(px.x() - 4) + " " + fmt(px.y()) + "h8M" + fmt(px.x()) + " " + fmt(px.y() - 4) +
             "v8\" stroke=\"#00e5ff\" stroke-width=\"1.5\"/>\n";
      }
      line += "recognized at (" + fmt(x.position.x()) + ", " + fmt(x.position.y()) + ", " + fmt(x.position.z()) + ") m, " +
              std::to_string(x.points) + " points";
    } else {
      line += std::string("not reported: ") + to_string(x.why) + (x.points > 0 ? " (" + std::to_string(x.points) + " points)" : "");
    }
    s += "<text x=\"6\" y=\"" + y + "\">" + line + "</text>\n";
  }
  s += "</svg>\n";
  return s;
}

}  // namespace hifes::perception
