// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Error types and the throw helpers every fault goes through. hifes reports faults by
/// throwing these types; it is not meant to be built with -fno-exceptions.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

namespace hifes {

/// @brief A broken documented precondition at the API boundary (size mismatch, NaN, bad name).
///
/// what() is the whole text; message() is the fault alone, without the "hifes::function: "
/// prefix of a precondition or the location of a ParseError, for a caller that puts the
/// fault at its own place (a reader at the line that gave the value).
class InvalidArgument : public std::invalid_argument {
 public:
  /// @brief what() and message() are both @p what.
  explicit InvalidArgument(const std::string& what) : std::invalid_argument(what), message_(what) {}
  /// @brief what() and message() are both @p what.
  explicit InvalidArgument(const char* what) : InvalidArgument(std::string(what)) {}
  /// @brief what() is @p what, message() is @p message.
  InvalidArgument(const std::string& what, std::string message)
      : std::invalid_argument(what), message_(std::move(message)) {}
  /// @brief The fault without its prefix or location.
  [[nodiscard]] const std::string& message() const noexcept { return message_; }

 private:
  std::string message_;
};

/// @brief A fault in a text input (track file, script, PDDL): where it is and what was wrong.
///
/// what() is "source:line:column: message", the form compilers use, so editors can jump to it;
/// "source:line: message" when the column is 0 and "source: message" when the line is 0 (a
/// fault of the whole input, such as its size).
class ParseError : public InvalidArgument {
 public:
  /// @brief The fault @p message at @p line and @p column of @p source (0: not known).
  ParseError(std::string source, std::size_t line, std::size_t column, const std::string& message)
      : InvalidArgument(located(source, line, column) + message, message),
        source_(std::move(source)),
        line_(line),
        column_(column) {}
  /// @brief The file name (or "<stdin>", or what the caller named the stream).
  [[nodiscard]] const std::string& source() const noexcept { return source_; }
  /// @brief 1-based line of the fault; 0 for a fault of the whole input.
  [[nodiscard]] std::size_t line() const noexcept { return line_; }
  /// @brief 1-based column (in bytes) of the fault; 0 when only the line is known.
  [[nodiscard]] std::size_t column() const noexcept { return column_; }

 private:
  static std::string located(const std::string& source, std::size_t line, std::size_t column) {
    std::string at = source;
    if (line > 0) at += ":" + std::to_string(line);
    if (line > 0 && column > 0) at += ":" + std::to_string(column);
    return at + ": ";
  }
  std::string source_;
  std::size_t line_;
  std::size_t column_;
};

/// @brief A documented ceiling reached: a size, a count or a line length beyond what hifes
/// takes (docs/reliability.md). The input may be well-formed; it is more than the limit.
///
/// Located like every ParseError (line 0: the whole input). The command-line program exits 3.
class LimitError : public ParseError {
 public:
  /// @brief As ParseError's: the limit's fault @p message at @p line and @p column of @p source.
  using ParseError::ParseError;
};

namespace detail {
// hifes reports every fault by throwing; it is not built for -fno-exceptions (docs/style.md).

/// A broken precondition of the function @p where.
[[noreturn]] inline void fail_precondition(const char* where, const std::string& what) {
  throw InvalidArgument(std::string("hifes::") + where + ": " + what, what);
}

/// A fault in a text input at @p source, @p line, @p column (0: not known).
[[noreturn]] inline void fail_parse(const std::string& source, std::size_t line, std::size_t column,
                                    const std::string& what) {
  throw ParseError(source, line, column, what);
}

/// Throws InvalidArgument with @p what as it is: user-facing, it starts with the file's name.
[[noreturn]] inline void fail_input(const std::string& what) { throw InvalidArgument(what); }

/// A documented limit reached, at @p source (line and column 0 when the whole input is meant).
[[noreturn]] inline void fail_limit(const std::string& source, std::size_t line, std::size_t column,
                                    const std::string& what) {
  throw LimitError(source, line, column, what);
}
}  // namespace detail
}  // namespace hifes

/// @brief Throws hifes::InvalidArgument naming the calling function when @p cond is false.
#define HIFES_REQUIRE(cond, msg)                                      \
  do {                                                                \
    if (!(cond)) ::hifes::detail::fail_precondition(__func__, (msg)); \
  } while (false)

#ifndef HIFES_ASSERT
#include <cassert>
/// @brief Internal invariant check; define HIFES_ASSERT before including hifes to override.
#define HIFES_ASSERT(cond) assert(cond)
#endif
