// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Stage umbrella: the track-sequence container, object names and the track file reader and writer
/// (namespace hifes).

#include <hifes/track/io.hpp>
#include <hifes/track/names.hpp>
#include <hifes/track/sequence.hpp>
