// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The paper's four tasks T1..T4 (Sec. V-A) as demonstration scripts.
///
/// World frame: x forward from the robot, y left, z up, metres. The table top is at z = 0.70,
/// the shelf board at z = 1.00, both inside the camera's view region.

#include <hifes/detail/extern_template.hpp>
#include <hifes/sim/demonstration.hpp>
#include <hifes/sim/script_io.hpp>

#include <string>

namespace hifes::sim {

/// @brief Options shared by the paper's tasks.
struct PaperTaskOptions {
  bool frame_out = true;          ///< the camera looks away for a few seconds while objects are carried
  double dropout = 0.02;          ///< random tracker drop-outs per object per frame
  double rate_hz = 15.0;          ///< the tracker's frame rate (Hz)
  double position_sigma = 0.002;  ///< the tracker's position noise (m, standard deviation)
};

/// @brief The scene of every paper task: table and shelf regions and the camera's view.
[[nodiscard]] HIFES_INLINE Script paper_scene(const PaperTaskOptions& opt)
#if HIFES_BODIES
{
  Script s;
  s.places.push_back({"table", Eigen::Vector3d(0.25, -0.55, 0.65), Eigen::Vector3d(0.95, 0.55, 0.95)});
  s.places.push_back({"shelf", Eigen::Vector3d(0.30, 0.85, 0.95), Eigen::Vector3d(0.95, 1.55, 1.30)});
  s.tracker.rate_hz = opt.rate_hz;
  s.tracker.dropout = opt.dropout;
  s.tracker.position_sigma = opt.position_sigma;
  s.tracker.view_min = Eigen::Vector3d(0.1, -0.8, 0.5);
  s.tracker.view_max = Eigen::Vector3d(1.2, 1.8, 1.8);
  return s;
}
#else
    ;
#endif

/// @brief Task @p n of the paper (1..4). @throws InvalidArgument for any other number.
///
/// - T1: two dishes on the table are carried (one in each hand, together) to the shelf.
/// - T2: the orange dish is stacked on the green one, and the stack is carried to the shelf.
/// - T3: the penguin and the box are carried to the shelf, one after the other.
/// - T4: the penguin is put into the box, and the box is carried to the shelf.
[[nodiscard]] HIFES_INLINE Script paper_task(int n, const PaperTaskOptions& opt = {})
#if HIFES_BODIES
{
  HIFES_REQUIRE(n >= 1 && n <= 4, "the paper has tasks 1 to 4, got " + std::to_string(n));
  Script s = paper_scene(opt);
  const auto dish = [](const char* name, double x, double y) {
    return SimObject{name, Shape::Dish, 0.09, 0.02, Eigen::Vector3d(x, y, 0.71)};
  };
  Action a;
  switch (n) {
    case 1:
      s.objects = {dish("dish-green", 0.55, -0.20), dish("dish-orange", 0.55, 0.20)};
      s.actions.push_back(
          {ActionKind::Move, "dish-green", "", Eigen::Vector3d(0.60, 1.00, 1.01), 1.5, 4.0, 0.15});
      s.actions.push_back(
          {ActionKind::Move, "dish-orange", "", Eigen::Vector3d(0.60, 1.35, 1.01), 1.6, 4.0, 0.15});
      s.duration = 8.0;
      if (opt.frame_out) s.tracker.frame_outs.push_back({2.6, 4.6});
      break;
    case 2:
      s.objects = {dish("dish-green", 0.55, -0.15), dish("dish-orange", 0.55, 0.20)};
      s.actions.push_back({ActionKind::PutOn, "dish-orange", "dish-green", {}, 1.0, 2.0, 0.12});
      s.actions.push_back(
          {ActionKind::Move, "dish-green", "", Eigen::Vector3d(0.60, 1.15, 1.01), 4.5, 4.0, 0.15});
      s.duration = 10.5;
      if (opt.frame_out) s.tracker.frame_outs.push_back({5.6, 7.6});
      break;
    case 3:
      s.objects = {SimObject{"red-penguin", Shape::Toy, 0.04, 0.10, Eigen::Vector3d(0.55, 0.20, 0.75)},
                   SimObject{"orange-box", Shape::Box, 0.09, 0.12, Eigen::Vector3d(0.55, -0.15, 0.76)}};
      s.actions.push_back(
          {ActionKind::Move, "red-penguin", "", Eigen::Vector3d(0.60, 1.35, 1.05), 1.0, 3.5, 0.15});
      s.actions.push_back(
          {ActionKind::Move, "orange-box", "", Eigen::Vector3d(0.60, 1.00, 1.06), 5.5, 3.5, 0.15});
      s.duration = 10.5;
      if (opt.frame_out) s.tracker.frame_outs.push_back({2.0, 3.5});
      break;
    default:
      s.objects = {SimObject{"red-penguin", Shape::Toy, 0.04, 0.10, Eigen::Vector3d(0.55, 0.20, 0.75)},
                   SimObject{"orange-box", Shape::Box, 0.09, 0.12, Eigen::Vector3d(0.55, -0.15, 0.76)}};
      s.actions.push_back({ActionKind::PutInto, "red-penguin", "orange-box", {}, 1.0, 2.5, 0.15});
      s.actions.push_back(
          {ActionKind::Move, "orange-box", "", Eigen::Vector3d(0.60, 1.15, 1.06), 5.0, 4.0, 0.15});
      s.duration = 11.0;
      if (opt.frame_out) s.tracker.frame_outs.push_back({6.0, 8.0});
      break;
  }
  return s;
}
#else
    ;
#endif

/// @brief The script @p what names: "t1".."t4" (either case) are the paper's tasks
/// (paper_task()), anything else a script file (read_script_file()). Without
/// PaperTaskOptions::frame_out a file's frame-outs are dropped too.
/// @throws ParseError (and what read_script_file() throws) on a bad file.
[[nodiscard]] HIFES_INLINE Script load_script(const std::string& what, const PaperTaskOptions& opt = {})
#if HIFES_BODIES
{
  if (what.size() == 2 && (what[0] == 't' || what[0] == 'T') && what[1] >= '1' && what[1] <= '4')
    return paper_task(what[1] - '0', opt);
  Script script = read_script_file(what);
  if (!opt.frame_out) script.tracker.frame_outs.clear();
  return script;
}
#else
    ;
#endif

}  // namespace hifes::sim
