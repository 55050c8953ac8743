// SPDX-License-Identifier: BSD-3-Clause
// The argument list, the flag tables and the inputs every command shares (commands.hpp).
#include "commands.hpp"

#include <hifes/input.hpp>
#include <hifes/track/io.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>

namespace hifes_cli {

Args::Args(int argc, char** argv) : v_(argv + 1, argv + argc) {}

std::string Args::next(const std::string& what) {
  if (empty()) throw UsageError("expected " + what);
  return v_[i_++];
}

double Args::number(const std::string& flag) {
  const std::string s = next("a number after " + flag);
  const auto d = hifes::parse_number(s);
  if (!d) throw UsageError("expected a finite number after " + flag + ", got '" + s + "'");
  return *d;
}

double Args::whole(const std::string& flag, double lo, double hi, const std::string& expected) {
  const double d = number(flag);
  if (d < lo || d > hi || d != std::floor(d)) throw UsageError(expected + ", got " + hifes::format_number(d));
  return d;
}

void parse_flags(Args& args, const std::string& command, const Flags& flags,
                 const std::function<void(const std::string&)>& operand) {
  while (!args.empty()) {
    const std::string a = args.next("an argument");
    const auto f = std::find_if(flags.begin(), flags.end(), [&](const auto& x) { return x.first == a; });
    if (f != flags.end())
      f->second();
    else if (operand && !(a.size() > 1 && a[0] == '-'))
      operand(a);
    else
      throw UsageError("unknown option '" + a + "' for " + command);
  }
}

hifes::TrackSequence<double> read_input(const std::string& path) {
  hifes::TrackReadOptions options;
  options.within_inference_limits = true;
  return path == "-" ? hifes::read_track(std::cin, "<stdin>", options)
                     : hifes::read_track_file(path, options);
}

std::uint64_t parse_seed(Args& args) {
  return static_cast<std::uint64_t>(
      args.whole("--seed", 0, 1e15, "--seed: expected a whole seed in 0..1e15"));
}

}  // namespace hifes_cli
