// SPDX-License-Identifier: BSD-3-Clause
// The compiled mode's check (tests/CMakeLists.txt): this program is built twice, header-only and
// against hifes::compiled, and a ctest compares what the two write for each shipped track:
// `observe --json` and `reproduce --motion --json`, as the command-line program writes them.
// Usage: hifes_mode_check FILE.csv
#include <hifes/motion/motion.hpp>
#include <hifes/report/write.hpp>
#include <hifes/reproduce.hpp>
#include <hifes/track/io.hpp>

#include <iostream>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const auto seq = hifes::read_track_file(argv[1]);
  hifes::ObserveOptions observe;
  observe.params = hifes::parameters_for(seq);
  hifes::write_json(std::cout, hifes::observe(seq, observe));
  hifes::PipelineOptions opt;
  opt.observe = observe;
  opt.motion = true;
  const auto r = hifes::reproduce(seq, opt);
  if (!r.planned()) return 1;
  hifes::write_motion_json(std::cout, r.task, r.plan(), *r.motion);
  return 0;
}
