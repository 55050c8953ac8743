// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The input layer every file and stream hifes reads goes through: only regular files
/// where a file is expected, a size and a line-length limit per kind of input, CRLF accepted,
/// and messages that name the file (and line) first.
///
/// | kind | `InputLimits` | whole input | one line |
/// |---|---|---|---|
/// | track file | `input_limits::track` | 4 GiB | 64 KiB |
/// | generator script | `input_limits::script` | 16 MiB | 4096 bytes |
/// | PDDL domain or problem | `input_limits::pddl` | 64 MiB | 1 MiB |
/// | plan | `input_limits::plan` | 16 MiB | 64 KiB |
/// | frame directory text | `input_limits::frame_text` | 16 MiB | 4096 bytes |
/// | image (PPM, PGM) | `input_limits::image` | 256 MiB | (binary) |
/// | `hifes fk`/`ik` standard input | `input_limits::kinematics` | (a stream) | 4096 bytes |
///
/// The frame directory's text files are `camera.txt`, `objects.txt` and `frames.txt`.
/// Code that reads with other limits passes its own InputLimits.

#include <hifes/detail/extern_template.hpp>
#include <hifes/detail/text.hpp>
#include <hifes/errors.hpp>

#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <istream>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace hifes {

/// @brief Size limits of one kind of input.
struct InputLimits {
  std::size_t max_bytes = std::size_t{64} << 20;  ///< the whole input
  std::size_t max_line = 4096;                    ///< one line, without its line end (0: binary, no lines)
  const char* kind = "input";                     ///< named in the messages
};

/// @brief The limits of each kind of input (see the file comment).
namespace input_limits {
/// @brief Track files: 4 GiB, lines of 64 KiB.
inline constexpr InputLimits track{std::size_t{4} << 30, std::size_t{1} << 16, "track file"};
/// @brief Demonstration scripts: 16 MiB, lines of 4 KiB.
inline constexpr InputLimits script{std::size_t{16} << 20, 4096, "script"};
/// @brief PDDL domains and problems: 64 MiB, lines of 1 MiB.
inline constexpr InputLimits pddl{std::size_t{64} << 20, std::size_t{1} << 20, "PDDL file"};
/// @brief Plan files: 16 MiB, lines of 64 KiB.
inline constexpr InputLimits plan{std::size_t{16} << 20, std::size_t{64} << 10, "plan"};
/// @brief The text files of a frame directory: 16 MiB, lines of 4 KiB.
inline constexpr InputLimits frame_text{std::size_t{16} << 20, 4096, "frame directory file"};
/// @brief Images (PPM, PGM): 256 MiB.
inline constexpr InputLimits image{std::size_t{256} << 20, 0, "image"};
/// @brief FK and IK line input: 1 TiB (a stream), lines of 4 KiB.
inline constexpr InputLimits kinematics{std::size_t{1} << 40, 4096, "kinematics input"};
}  // namespace input_limits

/// @brief Checks that @p path names a regular file within @p limits; returns its size.
/// @throws InvalidArgument "PATH: is a directory, expected a file", "...: is not a regular file",
/// "...: cannot open: REASON"; LimitError "...: N bytes, more than the M a KIND may have".
HIFES_INLINE std::size_t require_regular_file(const std::string& path, const InputLimits& limits)
#if HIFES_BODIES
{
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) {
    detail::fail_input(path + ": cannot open: " + (ec ? ec.message() : std::string("no such file")));
  }
  if (std::filesystem::is_directory(st))
    detail::fail_input(path + ": is a directory, expected a " + limits.kind);
  if (!std::filesystem::is_regular_file(st)) {
    detail::fail_input(path + ": is not a regular file (a device, a pipe or a socket), expected a " +
                       std::string(limits.kind));
  }
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) detail::fail_input(path + ": cannot open: " + ec.message());
  if (size > limits.max_bytes) {
    detail::fail_limit(path, 0, 0,
                       std::to_string(size) + " bytes, more than the " + std::to_string(limits.max_bytes) +
                           " a " + limits.kind + " may have");
  }
  return static_cast<std::size_t>(size);
}
#else
    ;
#endif

/// @brief Opens @p path for reading after require_regular_file().
HIFES_INLINE std::ifstream open_input(const std::string& path, const InputLimits& limits)
#if HIFES_BODIES
{
  (void)require_regular_file(path, limits);
  std::ifstream in(path, std::ios::binary);
  if (!in) detail::fail_input(path + ": cannot open: " + std::strerror(errno));
  return in;
}
#else
    ;
#endif

/// @brief Reads the text file at @p path whole, within @p limits, with CRLF line ends made LF.
/// @throws InvalidArgument (see require_regular_file), or LimitError at the first line longer
/// than the limit.
[[nodiscard]] HIFES_INLINE std::string read_text_file(const std::string& path, const InputLimits& limits)
#if HIFES_BODIES
{
  const std::size_t size = require_regular_file(path, limits);
  std::ifstream in(path, std::ios::binary);
  if (!in) detail::fail_input(path + ": cannot open: " + std::strerror(errno));
  std::string text(size, '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (static_cast<std::size_t>(in.gcount()) != size)
    detail::fail_input(path + ": read failed: the file changed while it was read");
  std::string out;
  out.reserve(text.size());
  std::size_t line = 1, column = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') continue;
    if (c == '\n') {
      ++line, column = 0;
    } else if (limits.max_line != 0 && ++column > limits.max_line) {
      detail::fail_limit(
          path, line, limits.max_line + 1,
          "expected a line of at most " + std::to_string(limits.max_line) + " bytes, found a longer one");
    }
    out += c;
  }
  return out;
}
#else
    ;
#endif

/// @brief Why read_line() stopped.
enum class LineStatus : std::uint8_t { Line, End, TooLong };

/// @brief Reads one line of @p in into @p line without its line end ("\n" or "\r\n"). A line
/// longer than @p max_line bytes is TooLong as soon as its byte max_line + 1 is read (the rest
/// stays unread), so a stream with no line ends (/dev/zero) costs neither time nor memory.
HIFES_INLINE LineStatus read_line(std::istream& in, std::string& line, std::size_t max_line)
#if HIFES_BODIES
{
  line.clear();
  std::streambuf* sb = in.rdbuf();
  if (!sb) return LineStatus::End;
  bool any = false;
  for (;;) {
    const int c = sb->sbumpc();
    if (c == std::char_traits<char>::eof()) {
      in.setstate(std::ios::eofbit);
      if (!any) return LineStatus::End;
      break;
    }
    any = true;
    if (c == '\n') break;
    line += static_cast<char>(c);
    // One byte of slack for the '\r' of a CRLF line end.
    if (line.size() > max_line + 1 || (line.size() == max_line + 1 && line.back() != '\r'))
      return LineStatus::TooLong;
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line.size() > max_line) return LineStatus::TooLong;
  return LineStatus::Line;
}
#else
    ;
#endif

/// @brief The finite decimal number @p text spells ("0.25", "-1e3"; no hex, inf or nan), or
/// nullopt. The same reading as every hifes reader.
[[nodiscard]] inline std::optional<double> parse_number(std::string_view text) {
  return detail::parse_decimal(text);
}

/// @brief @p v in the shortest form that reads back to the same double ("0.1", "200", "1e-07").
[[nodiscard]] inline std::string format_number(double v) { return detail::format_number(v); }

/// @brief Reads @p in line by line (at most @p limits.max_line bytes each) and calls
/// @p f(numbers, line) for every line that is not blank, with the @p count numbers it holds.
/// @p what names the numbers for the message ("8 joint angles in radians").
/// @throws ParseError at the line and column of a word that is not a finite number, and at the
///         line of a line with another count; LimitError at a line longer than the limit.
template <typename F>
void for_each_number_line(std::istream& in, const std::string& source, std::size_t count,
                          const std::string& what, F&& f,
                          const InputLimits& limits = input_limits::kinematics) {
  std::string line;
  std::vector<double> v;
  LineStatus st;
  for (std::size_t no = 1; (st = read_line(in, line, limits.max_line)) != LineStatus::End; ++no) {
    if (st == LineStatus::TooLong) {
      detail::fail_limit(
          source, no, limits.max_line + 1,
          "expected a line of at most " + std::to_string(limits.max_line) + " bytes, found a longer one");
    }
    if (detail::trim(line).empty()) continue;
    v.clear();
    for (const auto& w : detail::split_words(line)) {
      const auto d = detail::parse_decimal(w.text);
      if (!d)
        detail::fail_parse(source, no, w.column, "expected a finite number, found " + detail::quote(w.text));
      v.push_back(*d);
    }
    if (v.size() != count) {
      detail::fail_parse(
          source, no, 1,
          "expected " + std::to_string(count) + " numbers (" + what + "), found " + std::to_string(v.size()));
    }
    f(static_cast<const std::vector<double>&>(v), no);
  }
}

/// @brief Writes the file at @p path with @p write(stream), then closes it and checks that all
/// of it was written (a full disk or an unwritable folder is an error, not a short file).
/// @throws InvalidArgument "PATH: cannot write: REASON".
template <typename Write>
void write_file(const std::string& path, Write&& write) {
  std::ofstream out(path, std::ios::binary);
  if (!out) detail::fail_input(path + ": cannot write: " + std::strerror(errno));
  write(static_cast<std::ostream&>(out));
  out.close();
  if (out.fail()) detail::fail_input(path + ": cannot write: " + std::strerror(errno));
}

/// @brief Makes the directory @p dir with its parents (nothing when it exists).
/// @throws InvalidArgument "DIR: cannot create the directory: REASON".
HIFES_INLINE void make_directories(const std::string& dir)
#if HIFES_BODIES
{
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    detail::fail_input(dir + ": cannot create the directory" + (ec ? ": " + ec.message() : std::string()));
  }
}
#else
    ;
#endif

}  // namespace hifes
