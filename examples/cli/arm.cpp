// SPDX-License-Identifier: BSD-3-Clause
// hifes fk and hifes ik: batch kinematics of Aero's arms, one line in and one line out.
#include "commands.hpp"

#include <hifes/motion/aero.hpp>
#include <hifes/motion/pose_lines.hpp>

#include <iostream>

namespace hifes_cli {
namespace {

// fk and ik: the arm (--arm right|left, required) and its tip (--tip hand|grasp).
hifes::Chain<double> parse_arm(Args& args, const std::string& command, bool* position_only) {
  std::optional<hifes::Arm> arm;
  hifes::Tip tip = hifes::Tip::Hand;
  Flags flags = {{"--arm",
                  [&] {
                    const std::string v = args.next("right or left after --arm");
                    if (v != "right" && v != "left")
                      throw UsageError("unknown arm '" + v + "': expected right or left");
                    arm = v == "right" ? hifes::Arm::Right : hifes::Arm::Left;
                  }},
                 {"--tip", [&] {
                    const std::string v = args.next("hand or grasp after --tip");
                    if (v != "hand" && v != "grasp")
                      throw UsageError("unknown tip '" + v + "': expected hand or grasp");
                    tip = v == "hand" ? hifes::Tip::Hand : hifes::Tip::Grasp;
                  }}};
  if (position_only != nullptr) flags.emplace_back("--position-only", [=] { *position_only = true; });
  parse_flags(args, command, flags);
  if (!arm) throw UsageError("expected --arm right|left");
  return hifes::aero_arm<double>(*arm, tip);
}

}  // namespace

int cmd_fk(Args& args) {
  hifes::fk_lines(std::cin, std::cout, parse_arm(args, "fk", nullptr));
  return 0;
}

int cmd_ik(Args& args) {
  hifes::IkOptions opt;
  const auto chain = parse_arm(args, "ik", &opt.position_only);
  hifes::ik_lines(std::cin, std::cout, chain, opt);
  return 0;
}

}  // namespace hifes_cli
