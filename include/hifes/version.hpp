// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The hifes version. CMake parses these three lines.

/// @brief The major version (a change of it breaks the API).
#define HIFES_VERSION_MAJOR 0
/// @brief The minor version (0.x: a change of it may break the API).
#define HIFES_VERSION_MINOR 2
/// @brief The patch version.
#define HIFES_VERSION_PATCH 0

namespace hifes {
/// @brief The version as "MAJOR.MINOR.PATCH".
inline constexpr const char* version_string = "0.2.0";
}  // namespace hifes
