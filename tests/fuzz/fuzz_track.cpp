// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the track reader, then (for small sequences) the whole observation. Any
// exception other than hifes::InvalidArgument (ParseError is one) is a bug, as is any crash,
// sanitizer report, hang or leak.
#include <hifes/infer.hpp>
#include <hifes/report.hpp>
#include <hifes/sim.hpp>
#include <hifes/track.hpp>

#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::istringstream in(text);
  try {
    const auto seq = hifes::read_track(in, "fuzz.csv");
    if (seq.frame_count() * seq.object_count() <= 2000) {
      const auto r = hifes::observe(seq, {hifes::parameters_for(seq), {}});
      std::ostringstream out;
      hifes::write_track(out, seq);
      std::istringstream back(out.str());
      if (!(hifes::read_track(back, "round-trip") == seq)) std::abort();  // what is written reads back
      (void)r.goal_strings();
    }
  } catch (const hifes::InvalidArgument&) {
  }
  return 0;
}
