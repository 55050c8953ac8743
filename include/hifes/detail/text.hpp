// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Internal text helpers: strict decimal numbers, field splitting, shortest round-trip output.

#include <hifes/detail/extern_template.hpp>

#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace hifes::detail {

/// Strips ASCII spaces and tabs at both ends.
HIFES_INLINE std::string_view trim(std::string_view s)
#if HIFES_BODIES
{
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}
#else
    ;
#endif

/// True when @p s is a plain decimal number: [+-] digits [. digits] [e [+-] digits]
/// (at least one digit in the mantissa). Rejects nan, inf, hex and empty text.
HIFES_INLINE bool is_decimal(std::string_view s)
#if HIFES_BODIES
{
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
#else
    ;
#endif

/// Parses a finite plain decimal number of up to 1024 characters (a value printed with all its
/// digits, 0.1000...0001, is valid); nullopt for anything else (including overflow).
HIFES_INLINE std::optional<double> parse_decimal(std::string_view s)
#if HIFES_BODIES
{
  if (s.size() > 1024) return std::nullopt;
  // Clinger's fast path, for [+-]digits[.digits][e[+-]digits] with at most 15 digits and a
  // power of ten within 10^+-22: the value is m * 10^e or m / 10^-e with both operands exact
  // doubles, and one IEEE operation on exact operands is correctly rounded, as from_chars is,
  // so both paths give the same double.
  if (s.size() <= 24) {
    static constexpr double pow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                       1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    std::size_t i = !s.empty() && (s[0] == '-' || s[0] == '+') ? 1 : 0;
    std::uint64_t m = 0;
    int digits = 0, decimals = -1;
    for (; i < s.size(); ++i) {
      const char c = s[i];
      if (c >= '0' && c <= '9') {
        m = m * 10 + static_cast<std::uint64_t>(c - '0');
        ++digits;
        if (decimals >= 0) ++decimals;
      } else if (c == '.' && decimals < 0) {
        decimals = 0;
      } else {
        break;
      }
    }
    int e = decimals < 0 ? 0 : -decimals;
    bool ok = digits >= 1 && digits <= 15;
    if (ok && i < s.size()) {  // an exponent, or not a number
      ok = s[i] == 'e' || s[i] == 'E';
      ++i;
      const bool neg = i < s.size() && s[i] == '-';
      if (i < s.size() && (s[i] == '-' || s[i] == '+')) ++i;
      int x = 0, xdigits = 0;
      for (; ok && i < s.size() && s[i] >= '0' && s[i] <= '9' && xdigits < 4; ++i, ++xdigits)
        x = x * 10 + (s[i] - '0');
      ok = ok && xdigits >= 1 && i == s.size();
      e += neg ? -x : x;
    }
    if (ok && e >= -22 && e <= 22) {
      const double v = e >= 0 ? static_cast<double>(m) * pow10[e] : static_cast<double>(m) / pow10[-e];
      return s[0] == '-' ? -v : v;
    }
  }
  if (!is_decimal(s)) return std::nullopt;
  if (s.front() == '+') s.remove_prefix(1);
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}
#else
    ;
#endif

/// Shortest text that reads back to the same value (std::to_chars, locale independent).
template <typename T>
std::string format_number(T v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

/// @p v rounded to @p decimals (0..9) decimal places, written by format_number(): the text of
/// std::round(v x 10^decimals) / 10^decimals, the scale an exact power of ten.
HIFES_INLINE std::string format_rounded(double v, int decimals)
#if HIFES_BODIES
{
  static constexpr double scale[] = {1.0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};
  const double s = scale[decimals < 0 ? 0 : decimals > 9 ? 9 : decimals];
  return format_number(std::round(v * s) / s);
}
#else
    ;
#endif

/// The field of a CSV line, with the 1-based column where it starts.
struct Field {
  std::string_view text;
  std::size_t column;
};

/// Splits on ',' (no quoting: the track format has none), trimming spaces around each field.
HIFES_INLINE void split_fields_into(std::string_view line, std::vector<Field>& out)
#if HIFES_BODIES
{
  out.clear();
  const char* const base = line.data();
  const char* const end = base + line.size();
  const char* p = base;
  for (;;) {
    const char* field_end = p;
    while (field_end != end && *field_end != ',') ++field_end;  // fields are short: no memchr
    const char* comma = field_end != end ? field_end : nullptr;
    while (p < field_end && (*p == ' ' || *p == '\t')) ++p;
    const char* text_end = field_end;
    while (text_end > p && (text_end[-1] == ' ' || text_end[-1] == '\t')) --text_end;
    out.push_back(Field{std::string_view(p, static_cast<std::size_t>(text_end - p)),
                        static_cast<std::size_t>(p - base) + 1});
    if (comma == nullptr) return;
    p = comma + 1;
  }
}
#else
    ;
#endif
HIFES_INLINE std::vector<Field> split_fields(std::string_view line)
#if HIFES_BODIES
{
  std::vector<Field> out;
  split_fields_into(line, out);
  return out;
}
#else
    ;
#endif

/// Splits on runs of spaces and tabs.
HIFES_INLINE std::vector<Field> split_words(std::string_view line, std::size_t first_column = 1)
#if HIFES_BODIES
{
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
#else
    ;
#endif

/// Quotes a found value for an error message, shortened and with control bytes made visible.
HIFES_INLINE std::string quote(std::string_view s)
#if HIFES_BODIES
{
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
#else
    ;
#endif

}  // namespace hifes::detail
