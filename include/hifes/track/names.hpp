// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Object and place names: valid PDDL names, compared case-insensitively, kept lower case.

#include <hifes/detail/extern_template.hpp>
#include <hifes/errors.hpp>

#include <string>
#include <string_view>

namespace hifes {

/// @brief True when @p name is a letter followed by letters, digits, '-' or '_' (a PDDL name).
[[nodiscard]] HIFES_INLINE bool is_valid_name(std::string_view name) noexcept
#if HIFES_BODIES
{
  if (name.empty() || name.size() > 256) return false;
  const auto letter = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); };
  if (!letter(name.front())) return false;
  for (char c : name) {
    if (!(letter(c) || (c >= '0' && c <= '9') || c == '-' || c == '_')) return false;
  }
  return true;
}
#else
    ;
#endif

/// @brief The lower-case form of an ASCII name.
[[nodiscard]] HIFES_INLINE std::string to_lower_name(std::string_view name)
#if HIFES_BODIES
{
  std::string out(name);
  for (char& c : out) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return out;
}
#else
    ;
#endif

/// @brief Validates @p name and returns its canonical (lower-case) form.
/// @throws InvalidArgument if the name is not a valid PDDL name.
[[nodiscard]] HIFES_INLINE std::string canonical_name(std::string_view name)
#if HIFES_BODIES
{
  if (!is_valid_name(name)) {
    detail::fail_precondition("canonical_name",
                              "expected a name of a letter then letters, digits, '-' or '_' "
                              "(at most 256), got '" +
                                  std::string(name.substr(0, 64)) + "'");
  }
  return to_lower_name(name);
}
#else
    ;
#endif

}  // namespace hifes
