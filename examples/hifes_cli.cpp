// SPDX-License-Identifier: BSD-3-Clause
// The commands of the `hifes` command-line program (hifes_main.cpp): a thin layer over the library's calls
// (observe, the state table, reproduce, plan, validate, fk/ik, simulate, render, track). Exit codes: 0
// success, 1 a negative answer, 2 bad input or usage, 3 a limit reached (message on stderr); README.md.
#include "hifes_cli.hpp"

#include <hifes/hifes.hpp>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace {

constexpr const char* usage_text =
    "usage: hifes observe FILE.csv [--json | --explain] [--svg OUT.svg] [--d-near M] [--v-thr MPS]\n"
    "                              [--e-a MPS] [--a M]\n"
    "                              [--v-window S] [--gap-max S] [--without K1,...,K6] [--no-gate]\n"
    "                              [--paper] [--without EXTENSION,...]   (docs/algorithm.md)\n"
    "                              [--strict]   any sanity warning (units, object order) is exit 2\n"
    "                              [--why \"(on cup tray)\"]   why an expected goal or usage was not "
    "learned\n"
    "       hifes states FILE.csv    print every frame's state variables after K1..K6\n"
    "       hifes reproduce FILE.csv [--out DIR] [--two-hands] [--motion [--json]] [--strict] [observe "
    "flags]\n"
    "                              [--time-limit S] [--memory-limit MIB]\n"
    "                              observe, write the PDDL problem, plan with the fewest actions;\n"
    "                              --motion: arm, base pose and joints per step (--strict: unreachable is "
    "exit 1)\n"
    "       hifes plan DOMAIN.pddl PROBLEM.pddl [--no-symmetry] [--time-limit S] [--memory-limit MIB]\n"
    "                              plan any STRIPS problem (budget: 60 s, 1024 MiB)\n"
    "       hifes validate DOMAIN.pddl PROBLEM.pddl PLAN          check a plan by simulating it\n"
    "       hifes fk --arm right|left [--tip hand|grasp]     8 joints per line in, pose per line out\n"
    "       hifes ik --arm right|left [--tip hand|grasp] [--position-only]\n"
    "                              'px py pz qw qx qy qz' (or 'px py pz') per line in,\n"
    "                              'ok|fail q1..q8 position_error rotation_error' per line out\n"
    "       hifes simulate t1|t2|t3|t4|SCRIPT [--seed N] [--out FILE] [--truth]\n"
    "                              [--no-frame-out] [--dropout P] [--rate HZ] [--noise M]\n"
    "       hifes render t1|t2|t3|t4|SCRIPT DIR [--seed N] [--size WxH] [--no-hands] [--no-noise]\n"
    "                              [--no-frame-out]   RGB-D frames from Aero's head camera\n"
    "       hifes track DIR [--out FILE.csv] [--svg OUT.svg [--frame N]]\n"
    "                              colour-and-size tracker over a frame directory -> track file\n"
    "       hifes --version | --help\n"
    "FILE may be '-' for standard input. Flags override the file's '# param' lines.\n"
    "Exit status: 0 success; 1 a negative answer (plan/reproduce: no plan exists; validate: the plan is\n"
    "invalid; reproduce --motion --strict: a step cannot be reached); 2 bad input or usage (or output\n"
    "that cannot be written); 3 a documented limit reached (a size, a line length, the grounding, the\n"
    "search budget, memory); never another status. See README.md and docs/reliability.md.\n";

// Faults of hifes itself (not of the input) reported so far: the fuzz target's oracle.
int internal_errors = 0;

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Args {
 public:
  Args(int argc, char** argv) : v_(argv + 1, argv + argc) {}
  bool empty() const { return i_ >= v_.size(); }
  std::string next(const std::string& what) {
    if (empty()) throw UsageError("expected " + what);
    return v_[i_++];
  }
  double number(const std::string& flag) {
    const std::string s = next("a number after " + flag);
    const auto d = hifes::parse_number(s);
    if (!d) throw UsageError("expected a finite number after " + flag + ", got '" + s + "'");
    return *d;
  }

 private:
  std::vector<std::string> v_;
  std::size_t i_ = 0;
};

// A track file (or standard input), refused at once beyond the inference's size (exit 3).
hifes::TrackSequence<double> read_input(const std::string& path) {
  hifes::TrackReadOptions options;
  options.within_inference_limits = true;
  return path == "-" ? hifes::read_track(std::cin, "<stdin>", options)
                     : hifes::read_track_file(path, options);
}

// --time-limit S and --memory-limit MIB of plan and reproduce; false when @p a is neither.
bool budget_flag(const std::string& a, Args& args, hifes::plan::PlannerOptions& opt) {
  if (a != "--time-limit" && a != "--memory-limit") return false;
  const double v = args.number(a);
  if (!(v > 0.0) || v > 1e9)
    throw UsageError("expected a positive number up to 1e9 after " + a + ", got " + hifes::format_number(v));
  if (a == "--time-limit")
    opt.time_limit_s = v;
  else
    opt.memory_limit_bytes = static_cast<std::size_t>(v * 1024.0 * 1024.0);
  return true;
}

struct ObserveFlags {
  std::optional<std::string> file, svg, out_dir, why;
  bool json = false, explain = false, paper = false, strict = false, two_hands = false, motion = false;
  std::vector<std::pair<std::string, double>> overrides;  // parameter name, value
  std::vector<std::string> without;                       // in the order given, applied after --paper
  hifes::plan::PlannerOptions planner;
};

// Flags shared by observe and reproduce; `reproduce` adds --out, --two-hands, --motion and the budget.
ObserveFlags parse_observe_flags(Args& args, bool reproduce) {
  ObserveFlags f;
  const std::pair<const char*, const char*> params[] = {
      {"--d-near", "d_near"}, {"--v-thr", "v_thr"},       {"--e-a", "e_a"},        {"--a", "a_disp"},
      {"--a-disp", "a_disp"}, {"--v-window", "v_window"}, {"--gap-max", "gap_max"}};
  while (!args.empty()) {
    const std::string a = args.next("an argument");
    const auto param =
        std::find_if(std::begin(params), std::end(params), [&](const auto& p) { return a == p.first; });
    if (param != std::end(params))
      f.overrides.emplace_back(param->second, args.number(a));
    else if (a == "--json")
      f.json = true;
    else if (a == "--svg" && !reproduce)
      f.svg = args.next("a FILE after --svg");
    else if (a == "--explain" && !reproduce)
      f.explain = true;
    else if (a == "--no-gate")
      f.without.push_back("gate");
    else if (a == "--paper")
      f.paper = true;
    else if (a == "--strict")
      f.strict = true;
    else if (a == "--why" && !reproduce)
      f.why = args.next("a fact after --why, e.g. \"(on cup tray)\"");
    else if (a == "--out" && reproduce)
      f.out_dir = args.next("a directory after --out");
    else if (a == "--two-hands" && reproduce)
      f.two_hands = true;
    else if (a == "--motion" && reproduce)
      f.motion = true;
    else if (reproduce && budget_flag(a, args, f.planner))
      continue;
    else if (a == "--without") {
      std::stringstream ss(args.next("K1..K6 or an extension after --without"));
      for (std::string k; std::getline(ss, k, ',');) {
        if (!hifes::ObserveOptions{}.disable(k))
          throw UsageError("expected K1..K6, gate or one of " + std::string(hifes::Extensions::names) +
                           " after --without, got '" + k + "'");
        f.without.push_back(k);
      }
    } else if (a.size() > 1 && a[0] == '-')
      throw UsageError("unknown option '" + a + "' for " + (reproduce ? "reproduce" : "observe"));
    else if (f.file)
      throw UsageError("expected one FILE, got a second: '" + a + "'");
    else
      f.file = a;
  }
  if (!f.file) throw UsageError(std::string(reproduce ? "reproduce" : "observe") + " needs a FILE");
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

int cmd_observe(Args& args) {
  const auto f = parse_observe_flags(args, false);
  const auto seq = read_input(*f.file);
  if (f.json && f.explain) throw UsageError("--json and --explain cannot be used together");
  const auto r = hifes::observe(seq, observe_options(f, seq));
  if (f.svg) {
    hifes::TimelineOptions topt;
    topt.title = "Hi-Fes timeline: " + f.file->substr(f.file->find_last_of('/') + 1);
    hifes::write_file(*f.svg, [&](std::ostream& o) { hifes::write_timeline_svg(o, r, topt); });
  }
  if (f.why)
    std::cout << hifes::why_not(r, *f.why);
  else if (f.json)
    hifes::write_json(std::cout, r);
  else if (f.explain)
    hifes::write_explanation(std::cout, r);
  else
    hifes::write_text(std::cout, r);
  return 0;
}

// A negative answer of the planner: exit 1 when no plan exists, 3 when the budget ran out.
int no_plan(bool limit, const std::string& why) {
  if (limit)
    std::cerr << "hifes: " << why << "; --time-limit S and --memory-limit MIB raise the budget\n";
  else
    std::cerr << "hifes: " << why << '\n';
  return limit ? 3 : 1;
}

int cmd_reproduce(Args& args) {
  const auto f = parse_observe_flags(args, true);
  if (f.json && !f.motion)
    throw UsageError("--json with reproduce needs --motion (the plan with its motion as one JSON object)");
  if (f.out_dir) hifes::make_directories(*f.out_dir);  // before anything is printed
  const auto seq = read_input(*f.file);
  hifes::PipelineOptions opt;
  opt.observe = observe_options(f, seq);
  opt.problem.hands = f.two_hands ? hifes::Hands::TwoObjects : hifes::Hands::OneObject;
  opt.planner = f.planner;
  opt.motion = f.motion;
  const auto r = hifes::reproduce(seq, opt);
  using S = hifes::PipelineStatus;
  if (r.status == S::Unplannable) return no_plan(false, "no plan: " + r.why);
  if (r.status == S::Unsolvable) return no_plan(false, "no plan exists: " + r.why);
  if (r.status == S::LimitReached) return no_plan(true, r.why);
  if (f.out_dir)
    hifes::write_reproduction(*f.out_dir, r);  // the files first: nothing is printed before what can fail
  if (f.json)
    hifes::write_motion_json(std::cout, r.task, r.plan(), *r.motion);
  else if (r.motion)
    hifes::write_motion_text(std::cout, r.task, r.plan(), *r.motion);
  else
    for (const auto& s : r.steps()) std::cout << s << '\n';
  if (r.motion && !r.motion->ok()) {
    std::cerr << "hifes: " << r.motion->unreachable() << " step(s) of the plan cannot be reached by the arm"
              << (f.strict ? "" : " (reported above; --strict makes this exit 1)") << '\n';
    if (f.strict) return 1;
  }
  return 0;
}

hifes::plan::Task read_task(const std::string& dfile, const std::string& pfile) {
  const auto domain =
      hifes::pddl::parse_domain(hifes::read_text_file(dfile, hifes::input_limits::pddl), dfile);
  return hifes::plan::ground(
      domain,
      hifes::pddl::parse_problem(hifes::read_text_file(pfile, hifes::input_limits::pddl), domain, pfile));
}

int cmd_plan(Args& args) {
  const std::string dfile = args.next("a DOMAIN file"), pfile = args.next("a PROBLEM file");
  hifes::plan::PlannerOptions opt;
  while (!args.empty()) {
    const std::string a = args.next("an argument");
    if (a == "--no-symmetry")
      opt.symmetry = false;
    else if (!budget_flag(a, args, opt))
      throw UsageError("unknown option '" + a + "' for plan");
  }
  const auto task = read_task(dfile, pfile);
  const auto r = hifes::plan::astar(task, opt);
  if (r.status == hifes::plan::PlanStatus::Unsolvable)
    return no_plan(false, "no plan exists: " + hifes::plan::unsolvable_reason(task, r));
  if (r.status == hifes::plan::PlanStatus::LimitReached) return no_plan(true, hifes::plan::limit_reason(r));
  const auto v = hifes::plan::validate(task, r.plan);
  if (!v.valid) throw std::logic_error("the plan found does not validate: " + v.message);
  for (auto a : r.plan) std::cout << hifes::paper_form(task.actions[a]) << '\n';
  std::cerr << "; " << r.plan.size() << " actions, " << r.expanded << " states expanded\n";
  return 0;
}

int cmd_validate(Args& args) {
  const std::string dfile = args.next("a DOMAIN file"), pfile = args.next("a PROBLEM file"),
                    plan = args.next("a PLAN file");
  if (!args.empty()) throw UsageError("validate takes DOMAIN PROBLEM PLAN");
  const auto task = read_task(dfile, pfile);
  const auto v = hifes::plan::validate(
      task, hifes::plan::parse_plan(task, hifes::read_text_file(plan, hifes::input_limits::plan), plan));
  std::cout << (v.valid ? "valid" : "invalid: " + v.message) << '\n';
  return v.valid ? 0 : 1;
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

// The value of a flag that sets a script setting, in the setting's range (sim::setting_fault).
double setting_flag(Args& args, const std::string& flag, const char* setting) {
  const double v = args.number(flag);
  if (const auto fault = hifes::sim::setting_fault(setting, v)) throw UsageError(flag + ": " + *fault);
  return v;
}

std::uint64_t parse_seed(Args& args, const std::string& flag) {
  const double d = args.number(flag);
  if (d < 0 || d > 1e15 || d != static_cast<double>(static_cast<std::uint64_t>(d)))
    throw UsageError(flag + ": expected a whole seed in 0..1e15, got " + hifes::format_number(d));
  return static_cast<std::uint64_t>(d);
}

int cmd_render(Args& args) {
  const std::string what = args.next("t1..t4 or a SCRIPT after render");
  const std::string dir = args.next("a DIR after the script");
  std::uint64_t seed = 1;
  hifes::sim::PaperTaskOptions popt;
  hifes::perception::RenderOptions ro;
  int w = 320, h = 240;
  while (!args.empty()) {
    const std::string a = args.next("an argument");
    if (a == "--seed")
      seed = parse_seed(args, a);
    else if (a == "--no-hands")
      ro.hands = false;
    else if (a == "--no-noise")
      ro.color_noise = 0.0, ro.depth_noise = 0.0;
    else if (a == "--no-frame-out")
      popt.frame_out = false;
    else if (a == "--size") {
      const std::string v = args.next("WxH after --size");
      const auto x = v.find('x');
      const auto wv = x == std::string::npos ? std::nullopt : hifes::parse_number(v.substr(0, x));
      const auto hv = x == std::string::npos ? std::nullopt : hifes::parse_number(v.substr(x + 1));
      if (!wv || !hv || *wv < 16 || *hv < 16 || *wv > 4096 || *hv > 4096 || *wv != std::floor(*wv) ||
          *hv != std::floor(*hv))
        throw UsageError("expected --size WxH with whole numbers in 16..4096, got '" + v + "'");
      if (*wv * *hv > static_cast<double>(hifes::perception::render_max_frame_pixels))
        throw UsageError("expected --size WxH of at most " +
                         std::to_string(hifes::perception::render_max_frame_pixels) + " pixels, got '" + v +
                         "'");
      w = static_cast<int>(*wv), h = static_cast<int>(*hv);
    } else
      throw UsageError("unknown option '" + a + "' for render");
  }
  ro.intrinsics = hifes::perception::Intrinsics::from_fov(w, h, 1.4);
  const auto frames =
      hifes::perception::render_demonstration(dir, hifes::sim::load_script(what, popt), seed, ro, what);
  std::cout << "rendered " << frames << " frames of " << w << " x " << h << " to " << dir << '\n';
  return 0;
}

int cmd_track(Args& args) {
  const std::string dir = args.next("a frame DIR after track");
  std::optional<std::string> out, svg;
  std::optional<std::size_t> frame;
  while (!args.empty()) {
    const std::string a = args.next("an argument");
    if (a == "--out")
      out = args.next("a FILE after --out");
    else if (a == "--svg")
      svg = args.next("a FILE after --svg");
    else if (a == "--frame") {
      const double d = args.number(a);
      if (d < 0 || d != std::floor(d) || d > 1e9)
        throw UsageError("expected a frame index >= 0 after --frame");
      frame = static_cast<std::size_t>(d);
    } else
      throw UsageError("unknown option '" + a + "' for track");
  }
  if (frame && !svg) throw UsageError("--frame picks the frame for --svg");
  const auto d = hifes::perception::read_frame_directory(dir);
  if (svg) {
    const std::size_t i = frame.value_or(d.frames.size() / 2);
    if (i >= d.frames.size())
      throw UsageError("--frame: expected a frame index below " + std::to_string(d.frames.size()) +
                       " (the frames listed), got " + std::to_string(i));
    hifes::perception::write_frame_detections_svg(*svg, d, i);
  }
  const auto seq = hifes::perception::track_directory(d);
  if (out)
    hifes::write_track_file(*out, seq);
  else if (!svg)
    hifes::write_track(std::cout, seq);
  return 0;
}

int cmd_simulate(Args& args) {
  const std::string what = args.next("t1..t4 or a SCRIPT after simulate");
  std::uint64_t seed = 1;
  std::optional<std::string> out;
  bool truth = false;
  hifes::sim::PaperTaskOptions popt;
  std::optional<double> dropout, rate, noise;
  while (!args.empty()) {
    const std::string a = args.next("an argument");
    if (a == "--seed")
      seed = parse_seed(args, a);
    else if (a == "--out")
      out = args.next("a FILE after --out");
    else if (a == "--truth")
      truth = true;
    else if (a == "--no-frame-out")
      popt.frame_out = false;
    else if (a == "--dropout")
      dropout = setting_flag(args, a, "dropout");
    else if (a == "--rate")
      rate = setting_flag(args, a, "rate");
    else if (a == "--noise")
      noise = setting_flag(args, a, "noise");
    else
      throw UsageError("unknown option '" + a + "' for simulate");
  }
  hifes::sim::Script script = hifes::sim::load_script(what, popt);
  if (dropout) script.tracker.dropout = *dropout;
  if (rate) script.tracker.rate_hz = *rate;
  if (noise) script.tracker.position_sigma = *noise;
  if (const auto fault = hifes::sim::size_fault(script))
    throw hifes::LimitError(rate ? "--rate" : what, 0, 0, *fault);
  const auto demo = hifes::sim::generate(script, seed);
  if (out)
    hifes::write_track_file(*out, demo.track);
  else
    hifes::write_track(std::cout, demo.track);
  if (truth) hifes::sim::write_truth(out ? std::cout : std::cerr, demo.truth);
  return 0;
}

// fk and ik: the arm (--arm right|left, required) and its tip (--tip hand|grasp).
hifes::Chain<double> parse_arm(Args& args, bool* position_only) {
  std::optional<hifes::Arm> arm;
  hifes::Tip tip = hifes::Tip::Hand;
  while (!args.empty()) {
    const std::string a = args.next("an argument");
    if (a == "--arm") {
      const std::string v = args.next("right or left after --arm");
      if (v != "right" && v != "left") throw UsageError("unknown arm '" + v + "': expected right or left");
      arm = v == "right" ? hifes::Arm::Right : hifes::Arm::Left;
    } else if (a == "--tip") {
      const std::string v = args.next("hand or grasp after --tip");
      if (v != "hand" && v != "grasp") throw UsageError("unknown tip '" + v + "': expected hand or grasp");
      tip = v == "hand" ? hifes::Tip::Hand : hifes::Tip::Grasp;
    } else if (position_only != nullptr && a == "--position-only")
      *position_only = true;
    else
      throw UsageError("unknown option '" + a + "'");
  }
  if (!arm) throw UsageError("expected --arm right|left");
  return hifes::aero_arm<double>(*arm, tip);
}

int cmd_fk(Args& args) {
  hifes::fk_lines(std::cin, std::cout, parse_arm(args, nullptr));
  return 0;
}

int cmd_ik(Args& args) {
  hifes::IkOptions opt;
  const auto chain = parse_arm(args, &opt.position_only);
  hifes::ik_lines(std::cin, std::cout, chain, opt);
  return 0;
}

}  // namespace

int run_command(int argc, char** argv) {
  Args args(argc, argv);
  try {
    if (args.empty()) throw UsageError("expected a command");
    const std::string cmd = args.next("a command");
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
      std::cout << usage_text;
      return 0;
    }
    if (cmd == "--version") {
      std::cout << "hifes " << hifes::version_string << '\n';
      return 0;
    }
    const std::pair<const char*, int (*)(Args&)> commands[] = {{"observe", cmd_observe},
                                                               {"states", cmd_states},
                                                               {"simulate", cmd_simulate},
                                                               {"reproduce", cmd_reproduce},
                                                               {"plan", cmd_plan},
                                                               {"validate", cmd_validate},
                                                               {"fk", cmd_fk},
                                                               {"ik", cmd_ik},
                                                               {"render", cmd_render},
                                                               {"track", cmd_track}};
    for (const auto& [name, run] : commands)
      if (cmd == name) return run(args);
    throw UsageError("unknown command '" + cmd + "'");
  } catch (const UsageError& e) {
    std::cerr << "hifes: " << e.what() << '\n' << usage_text;
    return 2;
  } catch (const hifes::LimitError& e) {
    std::cerr << e.what() << '\n';
    return 3;
  } catch (const hifes::InvalidArgument& e) {
    std::cerr << e.what() << '\n';
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "hifes: out of memory\n";
    return 3;
  } catch (const std::exception& e) {
    // A fault of hifes itself, not of the input: still exit 2, never 1 (a negative answer).
    std::cerr << "hifes: internal error: " << e.what() << '\n';
    ++internal_errors;
    return 2;
  }
}

// Every command, then a check that standard output took all it was given (> /dev/full is exit 2).
int hifes_main(int argc, char** argv) {
  const int code = run_command(argc, argv);
  errno = 0;
  std::cout.flush();
  if (!std::cout) {
    std::cerr << "hifes: cannot write standard output"
              << (errno ? std::string(": ") + std::strerror(errno) : std::string()) << '\n';
    return 2;
  }
  return code;
}

int hifes_internal_errors() { return internal_errors; }
