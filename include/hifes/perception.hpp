// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Stage umbrella: perception (namespace hifes::perception): images, the colour tracker, frame
/// directories, pictures and the renderer.

#include <hifes/perception/colors.hpp>
#include <hifes/perception/demo_render.hpp>
#include <hifes/perception/frame_dir.hpp>
#include <hifes/perception/image.hpp>
#include <hifes/perception/picture.hpp>
#include <hifes/perception/render.hpp>
#include <hifes/perception/scene.hpp>
#include <hifes/perception/tracker.hpp>
