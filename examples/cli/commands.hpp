// SPDX-License-Identifier: BSD-3-Clause
// What the commands of the `hifes` program share: the argument list, its flag tables, the usage
// error (exit 2 with the usage text) and the inputs that several commands read.
#pragma once

#include <hifes/infer/observe.hpp>
#include <hifes/track/sequence.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace hifes_cli {

/// A mistake in the command line: exit 2, with the usage text.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The words after the program's name, taken one at a time.
class Args {
 public:
  Args(int argc, char** argv);
  bool empty() const { return i_ >= v_.size(); }
  /// The next word, or a UsageError "expected @p what".
  std::string next(const std::string& what);
  /// A finite number after @p flag.
  double number(const std::string& flag);
  /// A whole number in [lo, hi] after @p flag, or the message @p expected.
  double whole(const std::string& flag, double lo, double hi, const std::string& expected);

 private:
  std::vector<std::string> v_;
  std::size_t i_ = 0;
};

/// A command's flags, each with what it does.
using Flags = std::vector<std::pair<std::string, std::function<void()>>>;
/// Runs the flags in the order given; a word without a leading '-' goes to @p operand, anything
/// else is refused naming @p command.
void parse_flags(Args& args, const std::string& command, const Flags& flags,
                 const std::function<void(const std::string&)>& operand = nullptr);

/// A track file (or standard input for "-"), refused at once beyond the inference's size (exit 3).
hifes::TrackSequence<double> read_input(const std::string& path);

/// The observation flags that observe and reproduce share.
struct ObserveFlags {
  std::optional<std::string> file;                        ///< the track
  bool json = false, paper = false, strict = false;       ///< --json, --paper, --strict
  std::vector<std::pair<std::string, double>> overrides;  ///< parameter name, value
  std::vector<std::string> without;                       ///< in the order given, applied after --paper
};
/// The shared flags and the FILE, with @p extra (the command's own flags).
ObserveFlags parse_observe_flags(Args& args, const std::string& command, Flags extra);
/// The options those flags give for @p seq (its parameters, then the overrides).
hifes::ObserveOptions observe_options(const ObserveFlags& f, const hifes::TrackSequence<double>& seq);

/// --seed N of simulate and render.
std::uint64_t parse_seed(Args& args);

int cmd_observe(Args& args);
int cmd_states(Args& args);
int cmd_reproduce(Args& args);
int cmd_plan(Args& args);
int cmd_validate(Args& args);
int cmd_simulate(Args& args);
int cmd_render(Args& args);
int cmd_track(Args& args);
int cmd_fk(Args& args);
int cmd_ik(Args& args);

}  // namespace hifes_cli
