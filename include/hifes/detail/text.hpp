// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Internal text helpers: strict decimal numbers, field splitting, shortest round-trip output.

#include <charconv>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace hifes::detail {

/// Strips ASCII spaces and tabs at both ends.
inline std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

/// True when @p s is a plain decimal number: [+-] digits [. digits] [e [+-] digits]
/// (at least one digit in the mantissa). Rejects nan, inf, hex and empty text.
inline bool is_decimal(std::string_view s) {
  std::size_t i = 0;
  const std::size_t n = s.size();
  if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < n && s[i] >= '0' && s[i] <= '9') ++i, ++digits;
  if (i < n && s[i] == '.') {
    ++i;
    while (i < n && s[i] >= '0' && s[i] <= '9') ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
    std::size_t ed = 0;
    while (i < n && s[i] >= '0' && s[i] <= '9') ++i, ++ed;
    if (ed == 0) return false;
  }
  return i == n;
}

/// Parses a finite plain decimal number of up to 1024 characters (a value printed with all its
/// digits, 0.1000...0001, is valid); nullopt for anything else (including overflow).
inline std::optional<double> parse_decimal(std::string_view s) {
  if (s.size() > 1024 || !is_decimal(s)) return std::nullopt;
  if (s.front() == '+') s.remove_prefix(1);
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

/// Shortest text that reads back to the same value (std::to_chars, locale independent).
template <typename T>
std::string format_number(T v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

/// The field of a CSV line, with the 1-based column where it starts.
struct Field {
  std::string_view text;
  std::size_t column;
};

/// Splits on ',' (no quoting: the track format has none), trimming spaces around each field.
inline std::vector<Field> split_fields(std::string_view line) {
  std::vector<Field> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i) {
    if (i == line.size() || line[i] == ',') {
      std::string_view raw = line.substr(start, i - start);
      std::size_t lead = 0;
      while (lead < raw.size() && (raw[lead] == ' ' || raw[lead] == '\t')) ++lead;
      out.push_back(Field{trim(raw), start + lead + 1});
      start = i + 1;
    }
  }
  return out;
}

/// Splits on runs of spaces and tabs.
inline std::vector<Field> split_words(std::string_view line, std::size_t first_column = 1) {
  std::vector<Field> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t b = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > b) out.push_back(Field{line.substr(b, i - b), b + first_column});
  }
  return out;
}

/// Quotes a found value for an error message, shortened and with control bytes made visible.
inline std::string quote(std::string_view s) {
  std::string out = "'";
  std::size_t n = 0;
  for (char c : s) {
    if (++n > 40) {
      out += "...";
      break;
    }
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u >= 0x7f) {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[u >> 4];
      out += hex[u & 15];
    } else {
      out += c;
    }
  }
  return out + "'";
}

}  // namespace hifes::detail
