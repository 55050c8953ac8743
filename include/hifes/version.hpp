// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The hifes version. CMake parses these three lines.

#define HIFES_VERSION_MAJOR 0
#define HIFES_VERSION_MINOR 2
#define HIFES_VERSION_PATCH 0

namespace hifes {
/// @brief The version as "MAJOR.MINOR.PATCH".
inline constexpr const char* version_string = "0.2.0";
}  // namespace hifes
