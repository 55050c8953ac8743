// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the generator's script reader and its semantic checks, then the generator on
// scripts small enough to play quickly (at most 2,000 observations). Only hifes::InvalidArgument
// may be thrown.
#include <hifes/sim/script_io.hpp>

#include <cstdint>
#include <sstream>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const auto script = hifes::sim::read_script(in, "fuzz.script");
    const double observations =
        script.duration * script.tracker.rate_hz * static_cast<double>(script.objects.size());
    if (observations <= 2000) (void)hifes::sim::generate(script, 1);
  } catch (const hifes::InvalidArgument&) {
  }
  return 0;
}
