// SPDX-License-Identifier: BSD-3-Clause
// hifes observe and hifes states, and the flags observe and reproduce share.
#include "commands.hpp"

#include <hifes/infer/observe.hpp>
#include <hifes/infer/observer.hpp>
#include <hifes/input.hpp>
#include <hifes/report/states.hpp>
#include <hifes/report/timeline_svg.hpp>
#include <hifes/report/write.hpp>
#include <hifes/track/io.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

namespace hifes_cli {

ObserveFlags parse_observe_flags(Args& args, const std::string& command, Flags flags) {
  ObserveFlags f;
  flags.emplace_back("--json", [&] { f.json = true; });
  flags.emplace_back("--no-gate", [&] { f.without.push_back("gate"); });
  flags.emplace_back("--paper", [&] { f.paper = true; });
  flags.emplace_back("--strict", [&] { f.strict = true; });
  flags.emplace_back("--without", [&] {
    std::stringstream ss(args.next("K1..K6 or an extension after --without"));
    for (std::string k; std::getline(ss, k, ',');) {
      if (!hifes::ObserveOptions{}.disable(k))
        throw UsageError("expected K1..K6, gate or one of " + std::string(hifes::Extensions::names) +
                         " after --without, got '" + k + "'");
      f.without.push_back(k);
    }
  });
  for (const auto& [flag, name] : {std::pair<std::string, std::string>{"--d-near", "d_near"},
                                   {"--v-thr", "v_thr"},
                                   {"--e-a", "e_a"},
                                   {"--a", "a_disp"},
                                   {"--a-disp", "a_disp"},
                                   {"--v-window", "v_window"},
                                   {"--gap-max", "gap_max"}})
    flags.emplace_back(flag,
                       [&, flag = flag, name = name] { f.overrides.emplace_back(name, args.number(flag)); });
  parse_flags(args, command, flags, [&](const std::string& a) {
    if (f.file) throw UsageError("expected one FILE, got a second: '" + a + "'");
    f.file = a;
  });
  if (!f.file) throw UsageError(command + " needs a FILE");
  return f;
}

hifes::ObserveOptions observe_options(const ObserveFlags& f, const hifes::TrackSequence<double>& seq) {
  hifes::Parameters params = hifes::parameters_for(seq);
  for (const auto& [k, v] : f.overrides) {
    try {
      params.set(k, v);
    } catch (const hifes::InvalidArgument& e) {  // named by its flag: --d-near, --gap-max, ...
      std::string flag = "--" + k;
      std::replace(flag.begin() + 2, flag.end(), '_', '-');
      throw UsageError(flag + ": " + e.message());
    }
  }
  hifes::ObserveOptions opt = f.paper ? hifes::ObserveOptions::paper(params) : hifes::ObserveOptions{};
  opt.params = params;
  opt.strict = f.strict;
  for (const auto& w : f.without) (void)opt.disable(w);
  return opt;
}

namespace {
// observe --follow: the track read as it arrives, each event printed as a JSON line as soon as
// it is certain (hifes::Observer), then the result of the whole stream as without --follow.
// The observer releases the history it no longer reads (ObserverOptions::release_history; not
// with --strict), so a tracker may pipe rows for as long as it runs.
struct OutputGone {};  // standard output can no longer be written (a reader gone): stop reading

int follow(const ObserveFlags& f) {
  std::optional<hifes::Observer<double>> obs;
  const auto print = [&] {
    const auto& ch = obs->changes();
    hifes::write_json_changes(std::cout, *obs);
    if (!ch.events.empty() || !ch.relations_begun.empty() || !ch.relations_ended.empty() ||
        !ch.usages.empty() || ch.goals)
      std::cout.flush();
    if (!std::cout) throw OutputGone{};
  };
  const auto on_frame = [&](const hifes::TrackSequence<double>& header, double time,
                            const std::vector<hifes::Observation<double>>& frame) {
    if (!obs) {
      hifes::ObserverOptions options;
      options.observe = observe_options(f, header);
      options.release_history = !options.observe.strict;
      obs.emplace(header, options);
    }
    (void)obs->push(time, frame);
    print();
  };
  hifes::TrackReadOptions options;
  options.within_inference_limits = true;
  // The frames: the observer refuses what it cannot hold (those it holds); with --strict, all.
  options.count_frames = f.strict;
  try {
    if (*f.file == "-") {
      (void)hifes::read_track_frames<double>(std::cin, "<stdin>", on_frame, options);
    } else {
      std::ifstream in = hifes::open_input(*f.file, hifes::input_limits::track);
      (void)hifes::read_track_frames<double>(in, *f.file, on_frame, options);
    }
    (void)obs->finish();  // the reader refuses a track without a frame
    print();
  } catch (const OutputGone&) {
    return 2;
  }
  if (f.json)
    hifes::write_json(std::cout, obs->result());
  else
    hifes::write_text(std::cout, obs->result());
  return 0;
}
}  // namespace

int cmd_observe(Args& args) {
  std::optional<std::string> svg, why;
  bool explain = false, follow_input = false;
  const auto f = parse_observe_flags(
      args, "observe",
      {{"--svg", [&] { svg = args.next("a FILE after --svg"); }},
       {"--explain", [&] { explain = true; }},
       {"--follow", [&] { follow_input = true; }},
       {"--why", [&] { why = args.next("a fact after --why, e.g. \"(on cup tray)\""); }}});
  if (follow_input) {
    if (svg || explain || why) throw UsageError("--follow cannot be used with --svg, --explain or --why");
    return follow(f);
  }
  const auto seq = read_input(*f.file);
  if (f.json && explain) throw UsageError("--json and --explain cannot be used together");
  const auto r = hifes::observe(seq, observe_options(f, seq));
  if (svg) {
    hifes::TimelineOptions topt;
    topt.title = "Hi-Fes timeline: " + f.file->substr(f.file->find_last_of('/') + 1);
    hifes::write_file(*svg, [&](std::ostream& o) { hifes::write_timeline_svg(o, r, topt); });
  }
  if (why)
    std::cout << hifes::why_not(r, *why);
  else if (f.json)
    hifes::write_json(std::cout, r);
  else if (explain)
    hifes::write_explanation(std::cout, r);
  else
    hifes::write_text(std::cout, r);
  return 0;
}

int cmd_states(Args& args) {
  const std::string file = args.next("a FILE after states");
  if (!args.empty()) throw UsageError("states takes one FILE");
  const auto seq = read_input(file);
  hifes::ObserveOptions opt;
  opt.params = hifes::parameters_for(seq);
  hifes::write_state_table(std::cout, hifes::observe(seq, opt));
  return 0;
}

}  // namespace hifes_cli
