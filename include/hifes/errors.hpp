// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Error types and the one throw helper every precondition goes through.

#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace hifes {

/// @brief A broken documented precondition at the API boundary (size mismatch, NaN, bad name).
struct InvalidArgument : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// @brief A fault in a text input (track file, script, PDDL): where it is and what was wrong.
///
/// what() is "source:line:column: message", the form compilers use, so editors can jump to it.
class ParseError : public InvalidArgument {
 public:
  ParseError(std::string source, std::size_t line, std::size_t column, const std::string& message)
      : InvalidArgument(source + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
                        message),
        source_(std::move(source)),
        line_(line),
        column_(column),
        message_(message) {}
  /// @brief The file name (or "<stdin>", or what the caller named the stream).
  [[nodiscard]] const std::string& source() const noexcept { return source_; }
  /// @brief 1-based line of the fault.
  [[nodiscard]] std::size_t line() const noexcept { return line_; }
  /// @brief 1-based column (in bytes) of the fault.
  [[nodiscard]] std::size_t column() const noexcept { return column_; }
  /// @brief The message without the location.
  [[nodiscard]] const std::string& message() const noexcept { return message_; }

 private:
  std::string source_;
  std::size_t line_;
  std::size_t column_;
  std::string message_;
};

namespace detail {
/// Every precondition failure goes through here, so that -fno-exceptions builds abort instead.
[[noreturn]] inline void fail_precondition(const char* where, const std::string& what) {
#if defined(__cpp_exceptions) || defined(__EXCEPTIONS) || defined(_CPPUNWIND)
  throw InvalidArgument(std::string("hifes::") + where + ": " + what);
#else
  std::fprintf(stderr, "hifes::%s: %s\n", where, what.c_str());
  std::abort();
#endif
}

[[noreturn]] inline void fail_parse(const std::string& source, std::size_t line, std::size_t column,
                                    const std::string& what) {
#if defined(__cpp_exceptions) || defined(__EXCEPTIONS) || defined(_CPPUNWIND)
  throw ParseError(source, line, column, what);
#else
  std::fprintf(stderr, "%s:%zu:%zu: %s\n", source.c_str(), line, column, what.c_str());
  std::abort();
#endif
}
}  // namespace detail
}  // namespace hifes

/// @brief Throws hifes::InvalidArgument naming the calling function when @p cond is false.
#define HIFES_REQUIRE(cond, msg)                                          \
  do {                                                                    \
    if (!(cond)) ::hifes::detail::fail_precondition(__func__, (msg));     \
  } while (false)

#ifndef HIFES_ASSERT
#include <cassert>
/// @brief Internal invariant check; define HIFES_ASSERT before including hifes to override.
#define HIFES_ASSERT(cond) assert(cond)
#endif
