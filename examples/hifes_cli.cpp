// SPDX-License-Identifier: BSD-3-Clause
// The `hifes` command-line program: observe a demonstration, print its state variables, or
// generate demonstrations. Exit codes: 0 success, 1 a negative answer, 2 bad input or usage, 3 a
// limit reached (message on stderr); the table is in README.md.
#include <hifes/hifes.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdlib>
#include <filesystem>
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
    "                              [--why \"(on cup tray)\"]   why an expected goal or usage was not learned\n"
    "       hifes states FILE.csv    print every frame's state variables after K1..K5\n"
    "       hifes reproduce FILE.csv [--out DIR] [--two-hands] [--motion [--json]] [--strict] [observe flags]\n"
    "                              [--time-limit S] [--memory-limit MIB]\n"
    "                              observe, write the PDDL problem, plan with the fewest actions;\n"
    "                              --motion: arm, base pose and joints per step (--strict: unreachable is exit 1)\n"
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
    const auto d = hifes::detail::parse_decimal(s);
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
  return path == "-" ? hifes::read_track(std::cin, "<stdin>", options) : hifes::read_track_file(path, options);
}

struct ObserveFlags {
  std::optional<std::string> file;
  bool json = false;
  bool two_hands = false;
  bool motion = false;
  std::optional<std::string> svg;
  bool explain = false;
  bool gate = true;
  std::optional<std::string> out_dir;
  std::vector<std::pair<std::string, double>> overrides;
  hifes::KnowledgeSwitches rules;
  bool paper = false;
  bool strict = false;
  std::optional<std::string> why;
  std::vector<std::string> without;  // in the order given, applied after --paper
  hifes::plan::PlannerOptions planner;
};

// --time-limit S and --memory-limit MIB of plan and reproduce; false when @p a is neither.
bool budget_flag(const std::string& a, Args& args, hifes::plan::PlannerOptions& opt) {
  if (a != "--time-limit" && a != "--memory-limit") return false;
  const double v = args.number(a);
  if (!(v > 0.0) || v > 1e9) throw UsageError("expected a positive number up to 1e9 after " + a + ", got " + hifes::detail::format_number(v));
  if (a == "--time-limit") opt.time_limit_s = v;
  else opt.memory_limit_bytes = static_cast<std::size_t>(v * 1024.0 * 1024.0);
  return true;
}

// Flags shared by observe and reproduce; `reproduce` adds --out and --two-hands.
ObserveFlags parse_observe_flags(Args& args, bool reproduce) {
  ObserveFlags f;
  while (!args.empty()) {
    const std::string a = args.next("an argument");
    if (a == "--json") f.json = true;
    else if (a == "--svg" && !reproduce) f.svg = args.next("a FILE after --svg");
    else if (a == "--explain" && !reproduce) f.explain = true;
    else if (a == "--no-gate") f.without.push_back("gate");
    else if (a == "--paper") f.paper = true;
    else if (a == "--strict") f.strict = true;
    else if (a == "--why" && !reproduce) f.why = args.next("a fact after --why, e.g. \"(on cup tray)\"");
    else if (a == "--out" && reproduce) f.out_dir = args.next("a directory after --out");
    else if (a == "--two-hands" && reproduce) f.two_hands = true;
    else if (a == "--motion" && reproduce) f.motion = true;
    else if (reproduce && budget_flag(a, args, f.planner)) continue;
    else if (a == "--d-near") f.overrides.emplace_back("d_near", args.number(a));
    else if (a == "--v-thr") f.overrides.emplace_back("v_thr", args.number(a));
    else if (a == "--e-a") f.overrides.emplace_back("e_a", args.number(a));
    else if (a == "--a" || a == "--a-disp") f.overrides.emplace_back("a_disp", args.number(a));
    else if (a == "--v-window") f.overrides.emplace_back("v_window", args.number(a));
    else if (a == "--gap-max") f.overrides.emplace_back("gap_max", args.number(a));
    else if (a == "--without") {
      std::stringstream ss(args.next("K1..K6 or an extension after --without"));
      std::string k;
      while (std::getline(ss, k, ',')) {
        std::string low = k;
        for (auto& c : low) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        hifes::ObserveOptions probe;
        if (low == "k1" || low == "k2" || low == "k3" || low == "k4" || low == "k5" || low == "k6" || low == "gate" ||
            probe.ext.set(low.c_str(), false)) {
          f.without.push_back(low);
        } else {
          throw UsageError("expected K1..K6, gate or one of " + std::string(hifes::Extensions::names) + " after --without, got '" + k +
                           "'");
        }
      }
    } else if (a.size() > 1 && a[0] == '-') {
      throw UsageError("unknown option '" + a + "' for " + (reproduce ? "reproduce" : "observe"));
    } else if (f.file) {
      throw UsageError("expected one FILE, got a second: '" + a + "'");
    } else {
      f.file = a;
    }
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
  for (const auto& w : f.without) {
    if (w == "gate") opt.gate = false;
    else if (w == "k1") opt.rules.k1 = false;
    else if (w == "k2") opt.rules.k2 = false;
    else if (w == "k3") opt.rules.k3 = false;
    else if (w == "k4") opt.rules.k4 = false;
    else if (w == "k5") opt.rules.k5 = false;
    else if (w == "k6") opt.rules.k6 = false;
    else (void)opt.ext.set(w.c_str(), false);
  }
  return opt;
}

hifes::ObserveResult run_observe(const ObserveFlags& f, const hifes::TrackSequence<double>& seq) {
  return hifes::observe(seq, observe_options(f, seq));
}

int cmd_observe(Args& args) {
  const auto f = parse_observe_flags(args, false);
  const auto seq = read_input(*f.file);
  if (f.json && f.explain) throw UsageError("--json and --explain cannot be used together");
  const auto r = run_observe(f, seq);
  if (f.svg) {
    std::ofstream svg(*f.svg, std::ios::binary);
    if (!svg) throw hifes::InvalidArgument(*f.svg + ": cannot open for writing");
    hifes::TimelineOptions topt;
    topt.title = "Hi-Fes timeline: " + f.file->substr(f.file->find_last_of('/') + 1);
    hifes::write_timeline_svg(svg, r, topt);
    svg.close();
    if (svg.fail()) throw hifes::InvalidArgument(*f.svg + ": cannot write");
  }
  if (f.why) {
    std::cout << hifes::why_not(r, *f.why);
    return 0;
  }
  if (f.json) hifes::write_json(std::cout, r);
  else if (f.explain) hifes::write_explanation(std::cout, r);
  else hifes::write_text(std::cout, r);
  return 0;
}

// A PDDL file or a plan, through the input layer (regular files only, size and line limits).
std::string slurp(const std::string& path, const hifes::InputLimits& limits = hifes::input_limits::pddl) {
  return hifes::read_text_file(path, limits);
}

// Writes @p text to @p path and checks that it reached the file (a full disk is exit 2 with the path).
// Writes the file at @p path with @p write(stream), then closes and checks it.
template <typename Write>
void write_file_with(const std::string& path, Write&& write) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw hifes::InvalidArgument(path + ": cannot write: " + std::strerror(errno));
  write(out);
  out.close();
  if (out.fail()) throw hifes::InvalidArgument(path + ": cannot write: " + std::strerror(errno));
}

void write_file(const std::string& path, const std::string& text) {
  write_file_with(path, [&](std::ostream& out) { out << text; });
}

// Exit 0 with the plan, 1 when no plan exists, 3 when the search budget ran out.
int print_plan(const hifes::plan::Task& task, const hifes::plan::PlanResult& r, std::ostream& out) {
  if (r.status == hifes::plan::PlanStatus::Unsolvable) {
    std::cerr << "hifes: no plan exists: " << hifes::plan::unsolvable_reason(task, r) << '\n';
    return 1;
  }
  if (r.status == hifes::plan::PlanStatus::LimitReached) {
    char secs[32];
    std::snprintf(secs, sizeof secs, "%.2f", r.seconds);
    std::cerr << "hifes: the search stopped at its " << r.limit << " limit (" << secs << " s, "
              << r.memory_bytes / (1024 * 1024) << " MiB, " << r.expanded << " states expanded, " << r.stored
              << " stored): every plan has at least " << r.lower_bound
              << " actions, none was found; --time-limit S and --memory-limit MIB raise the budget\n";
    return 3;
  }
  const auto v = hifes::plan::validate(task, r.plan);
  if (!v.valid) {
    std::cerr << "hifes: internal error: the plan found does not validate: " << v.message << '\n';
    ++internal_errors;
    return 2;
  }
  for (auto a : r.plan) out << hifes::paper_form(task.actions[a]) << '\n';
  return 0;
}

int cmd_reproduce(Args& args) {
  const auto f = parse_observe_flags(args, true);
  if (f.json && !f.motion) throw UsageError("--json with reproduce needs --motion (the plan with its motion as one JSON object)");
  if (f.out_dir) {  // made (with its parents) before anything is printed, so a bad path fails first
    std::error_code ec;
    std::filesystem::create_directories(*f.out_dir, ec);
    if (ec || !std::filesystem::is_directory(*f.out_dir)) {
      throw hifes::InvalidArgument(*f.out_dir + ": cannot create the directory" + (ec ? ": " + ec.message() : std::string()));
    }
  }
  const auto seq = read_input(*f.file);
  const auto r = run_observe(f, seq);
  hifes::ReproduceOptions ro;
  ro.hands = f.two_hands ? hifes::Hands::TwoObjects : hifes::Hands::OneObject;
  const auto domain = hifes::tidy_domain();
  const auto problem = hifes::tidy_problem(r, seq, hifes::first_frame_state(r, seq), ro);
  const std::string problem_text = hifes::pddl::to_pddl(problem);
  const auto task = hifes::plan::ground(domain, hifes::pddl::parse_problem(problem_text, domain, "problem.pddl"));
  if (const auto why = hifes::why_unplannable(task, r)) {
    std::cerr << "hifes: no plan: " << *why << '\n';
    return 1;
  }
  const auto result = hifes::plan::astar(task, f.planner);
  std::ostringstream plan_text;
  const int code = print_plan(task, result, plan_text);
  if (code != 0) return code;
  if (f.out_dir) {  // the files first: nothing is printed before what can fail is written
    write_file(*f.out_dir + "/domain.pddl", hifes::tidy_domain_pddl());
    write_file(*f.out_dir + "/problem.pddl", problem_text);
    std::string val;
    for (auto a : result.plan) val += task.actions[a].text() + "\n";
    val += "; cost = " + std::to_string(result.plan.size()) + " (unit cost)\n";
    write_file(*f.out_dir + "/plan.txt", val);
  }
  std::optional<hifes::MotionPlan> motion;
  if (f.motion) motion = hifes::plan_motion(task, result.plan, hifes::motion_scene(r, seq));
  if (f.json) hifes::write_motion_json(std::cout, task, result.plan, *motion);
  else if (motion) hifes::write_motion_text(std::cout, task, result.plan, *motion);
  else std::cout << plan_text.str();
  if (motion && !motion->ok()) {
    std::cerr << "hifes: " << motion->unreachable() << " step(s) of the plan cannot be reached by the arm"
              << (f.strict ? "" : " (reported above; --strict makes this exit 1)") << '\n';
    if (f.strict) return 1;
  }
  return 0;
}

int cmd_plan(Args& args) {
  const std::string dfile = args.next("a DOMAIN file"), pfile = args.next("a PROBLEM file");
  hifes::plan::PlannerOptions opt;
  while (!args.empty()) {
    const std::string a = args.next("an argument");
    if (a == "--no-symmetry") opt.symmetry = false;
    else if (!budget_flag(a, args, opt)) throw UsageError("unknown option '" + a + "' for plan");
  }
  const auto domain = hifes::pddl::parse_domain(slurp(dfile), dfile);
  const auto task = hifes::plan::ground(domain, hifes::pddl::parse_problem(slurp(pfile), domain, pfile));
  const auto r = hifes::plan::astar(task, opt);
  const int code = print_plan(task, r, std::cout);
  if (code == 0) std::cerr << "; " << r.plan.size() << " actions, " << r.expanded << " states expanded\n";
  return code;
}

int cmd_validate(Args& args) {
  const std::string dfile = args.next("a DOMAIN file"), pfile = args.next("a PROBLEM file"), plan = args.next("a PLAN file");
  if (!args.empty()) throw UsageError("validate takes DOMAIN PROBLEM PLAN");
  const auto domain = hifes::pddl::parse_domain(slurp(dfile), dfile);
  const auto task = hifes::plan::ground(domain, hifes::pddl::parse_problem(slurp(pfile), domain, pfile));
  const auto v = hifes::plan::validate(task, hifes::plan::parse_plan(task, slurp(plan, hifes::input_limits::plan), plan));
  std::cout << (v.valid ? "valid" : "invalid: " + v.message) << '\n';
  return v.valid ? 0 : 1;
}

int cmd_states(Args& args) {
  const std::string file = args.next("a FILE after states");
  if (!args.empty()) throw UsageError("states takes one FILE");
  const auto seq = read_input(file);
  hifes::ObserveOptions opt;
  opt.params = hifes::parameters_for(seq);
  const auto r = hifes::observe(seq, opt);
  const auto& st = r.state.states;
  const auto src = [](hifes::Source s) {
    return s == hifes::Source::Observed || s == hifes::Source::Unknown ? std::string() : std::string("[") + hifes::to_string(s) + "]";
  };
  std::cout << "# time";
  for (const auto& n : r.objects) std::cout << " | " << n << ": recog move";
  for (const auto& p : st.pairs()) std::cout << " | " << r.objects[p.pair.first] << "~" << r.objects[p.pair.second] << ": dist comove hier";
  std::cout << "\n# [K1]..[K6] mark a value filled by that rule\n";
  for (std::size_t n = 0; n < st.frame_count(); ++n) {
    std::cout << hifes::detail::format_number(st.time(n));
    for (const auto& o : st.objects()) {
      std::cout << " | " << hifes::to_string(o.recognizability[n]) << ' ' << hifes::to_string(o.movement[n]) << src(o.movement.source(n));
    }
    for (const auto& p : st.pairs()) {
      const auto h = p.hierarchy[n];
      std::cout << " | " << hifes::to_string(p.distance[n]) << src(p.distance.source(n)) << ' '
                << hifes::to_string(p.co_movement[n]) << src(p.co_movement.source(n)) << ' '
                << hifes::to_string(h.kind) << (h.is_one_way() ? "(" + r.objects[h.front] + ")" : "")
                << src(p.hierarchy.source(n));
    }
    std::cout << '\n';
  }
  return 0;
}

hifes::sim::Script load_script(const std::string& what, const hifes::sim::PaperTaskOptions& popt) {
  if (what.size() == 2 && (what[0] == 't' || what[0] == 'T') && what[1] >= '1' && what[1] <= '4')
    return hifes::sim::paper_task(what[1] - '0', popt);
  auto script = hifes::sim::read_script_file(what);
  if (!popt.frame_out) script.tracker.frame_outs.clear();
  return script;
}

// The value of a flag that sets a script setting, in the setting's range (sim::detail::setting_fault).
double setting_flag(Args& args, const std::string& flag, const char* setting) {
  const double v = args.number(flag);
  if (const auto fault = hifes::sim::detail::setting_fault(setting, v)) throw UsageError(flag + ": " + *fault);
  return v;
}

std::uint64_t parse_seed(Args& args, const std::string& flag) {
  const double d = args.number(flag);
  if (d < 0 || d > 1e15 || d != static_cast<double>(static_cast<std::uint64_t>(d))) throw UsageError(flag + ": expected a whole seed in 0..1e15, got " + hifes::detail::format_number(d));
  return static_cast<std::uint64_t>(d);
}

// The most pixels `render` writes (1.25 GiB of images, about a minute of rendering), and in one
// frame (2048 x 2048: the renderer holds about 64 bytes a pixel, so under 400 MiB).
constexpr std::size_t render_max_pixels = std::size_t{1} << 28;
constexpr std::size_t render_max_frame_pixels = std::size_t{1} << 22;

int cmd_render(Args& args) {
  const std::string what = args.next("t1..t4 or a SCRIPT after render");
  const std::string dir = args.next("a DIR after the script");
  std::uint64_t seed = 1;
  hifes::sim::PaperTaskOptions popt;
  hifes::perception::RenderOptions ro;
  int w = 320, h = 240;
  while (!args.empty()) {
    const std::string a = args.next("an argument");
    if (a == "--seed") seed = parse_seed(args, a);
    else if (a == "--no-hands") ro.hands = false;
    else if (a == "--no-noise") ro.color_noise = 0.0, ro.depth_noise = 0.0;
    else if (a == "--no-frame-out") popt.frame_out = false;
    else if (a == "--size") {
      const std::string v = args.next("WxH after --size");
      const auto x = v.find('x');
      const auto wv = x == std::string::npos ? std::nullopt : hifes::detail::parse_decimal(v.substr(0, x));
      const auto hv = x == std::string::npos ? std::nullopt : hifes::detail::parse_decimal(v.substr(x + 1));
      if (!wv || !hv || *wv < 16 || *hv < 16 || *wv > 4096 || *hv > 4096 || *wv != std::floor(*wv) || *hv != std::floor(*hv))
        throw UsageError("expected --size WxH with whole numbers in 16..4096, got '" + v + "'");
      if (*wv * *hv > static_cast<double>(render_max_frame_pixels))
        throw UsageError("expected --size WxH of at most " + std::to_string(render_max_frame_pixels) + " pixels, got '" + v + "'");
      w = static_cast<int>(*wv), h = static_cast<int>(*hv);
    } else throw UsageError("unknown option '" + a + "' for render");
  }
  auto script = load_script(what, popt);
  script.tracker.dropout = 0.0;  // misses come from the pixels now
  std::vector<std::string> names;
  for (const auto& o : script.objects) names.push_back(hifes::canonical_name(o.name));
  if (const auto fault = hifes::perception::color_fault(names)) hifes::detail::fail_parse(what, script.objects[fault->first].line, 0, fault->second);
  const auto demo = hifes::sim::generate(script, seed);
  // What render writes is frames x pixels (5 bytes each): refused beyond render_max_pixels.
  const double pixels = static_cast<double>(demo.track.frame_count()) * w * h;
  if (pixels > static_cast<double>(render_max_pixels)) {
    hifes::detail::fail_limit(what, 0, 0, "expected at most " + std::to_string(render_max_pixels) + " pixels (frames x width x height) to render, found " +
                                              std::to_string(demo.track.frame_count()) + " frames x " + std::to_string(w) + " x " + std::to_string(h) +
                                              "; a shorter script or a smaller --size");
  }
  ro.intrinsics = hifes::perception::Intrinsics::from_fov(w, h, 1.4);
  hifes::perception::DemoRenderer renderer(script, demo, ro);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw hifes::InvalidArgument(dir + ": cannot create the directory" + (ec ? ": " + ec.message() : std::string()));
  hifes::perception::ObjectsFile objects{renderer.models(), script.places};
  std::vector<hifes::perception::FrameEntry> frames;
  for (std::size_t f = 0; f < renderer.frames(); ++f)
    frames.push_back(hifes::perception::write_frame(dir, f, renderer.render(f, seed).frame, renderer.camera().world_T_camera));
  hifes::perception::write_frame_directory(dir, renderer.camera(), objects, frames);
  std::ostringstream truth;
  truth << "# truth goals:";
  for (const auto& g : demo.truth.goals) truth << ' ' << g;
  truth << "\n# truth usages:";
  for (const auto& u : demo.truth.usages) truth << ' ' << u;
  truth << '\n';
  write_file(dir + "/truth.txt", truth.str());
  std::cout << "rendered " << frames.size() << " frames of " << w << " x " << h << " to " << dir << '\n';
  return 0;
}

int cmd_track(Args& args) {
  const std::string dir = args.next("a frame DIR after track");
  std::optional<std::string> out, svg;
  std::optional<std::size_t> frame;
  while (!args.empty()) {
    const std::string a = args.next("an argument");
    if (a == "--out") out = args.next("a FILE after --out");
    else if (a == "--svg") svg = args.next("a FILE after --svg");
    else if (a == "--frame") {
      const double d = args.number(a);
      if (d < 0 || d != std::floor(d) || d > 1e9) throw UsageError("expected a frame index >= 0 after --frame");
      frame = static_cast<std::size_t>(d);
    } else throw UsageError("unknown option '" + a + "' for track");
  }
  if (frame && !svg) throw UsageError("--frame picks the frame for --svg");
  const auto d = hifes::perception::read_frame_directory(dir);
  if (svg) {
    const std::size_t i = frame.value_or(d.frames.size() / 2);
    if (i >= d.frames.size()) throw UsageError("--frame: expected a frame index below " + std::to_string(d.frames.size()) + " (the frames listed), got " + std::to_string(i));
    const auto f = d.load(i);
    std::vector<hifes::perception::Detection> found;
    {  // the tracker's per-pixel buffers are freed before the picture is written
      hifes::perception::Tracker tracker(d.objects.models);
      found = tracker.detect(f);
    }
    write_file_with(*svg, [&](std::ostream& os) { hifes::perception::write_detections_svg(os, f, found, d.objects.models); });
  }
  const auto seq = hifes::perception::track_directory(d);
  if (out) hifes::write_track_file(*out, seq);
  else if (!svg) hifes::write_track(std::cout, seq);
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
    if (a == "--seed") seed = parse_seed(args, a);
    else if (a == "--out") out = args.next("a FILE after --out");
    else if (a == "--truth") truth = true;
    else if (a == "--no-frame-out") popt.frame_out = false;
    else if (a == "--dropout") dropout = setting_flag(args, a, "dropout");
    else if (a == "--rate") rate = setting_flag(args, a, "rate");
    else if (a == "--noise") noise = setting_flag(args, a, "noise");
    else throw UsageError("unknown option '" + a + "' for simulate");
  }
  hifes::sim::Script script = load_script(what, popt);
  if (dropout) script.tracker.dropout = *dropout;
  if (rate) script.tracker.rate_hz = *rate;
  if (noise) script.tracker.position_sigma = *noise;
  if (const auto fault = hifes::sim::detail::size_fault(script)) hifes::detail::fail_limit(rate ? "--rate" : what, 0, 0, *fault);
  const auto demo = hifes::sim::generate(script, seed);
  if (out) hifes::write_track_file(*out, demo.track);
  else hifes::write_track(std::cout, demo.track);
  if (truth) {
    std::ostream& o = out ? std::cout : std::cerr;
    o << "# truth goals:";
    for (const auto& g : demo.truth.goals) o << ' ' << g;
    o << "\n# truth usages:";
    for (const auto& u : demo.truth.usages) o << ' ' << u;
    o << '\n';
  }
  return 0;
}

struct ArmFlags {
  hifes::Arm arm = hifes::Arm::Right;
  hifes::Tip tip = hifes::Tip::Hand;
  bool position_only = false;
};

ArmFlags parse_arm_flags(Args& args, bool ik) {
  ArmFlags f;
  bool have_arm = false;
  while (!args.empty()) {
    const std::string a = args.next("an argument");
    if (a == "--arm") {
      const std::string v = args.next("right or left after --arm");
      if (v == "right") f.arm = hifes::Arm::Right;
      else if (v == "left") f.arm = hifes::Arm::Left;
      else throw UsageError("unknown arm '" + v + "': expected right or left");
      have_arm = true;
    } else if (a == "--tip") {
      const std::string v = args.next("hand or grasp after --tip");
      if (v == "hand") f.tip = hifes::Tip::Hand;
      else if (v == "grasp") f.tip = hifes::Tip::Grasp;
      else throw UsageError("unknown tip '" + v + "': expected hand or grasp");
    } else if (ik && a == "--position-only") {
      f.position_only = true;
    } else {
      throw UsageError("unknown option '" + a + "'");
    }
  }
  if (!have_arm) throw UsageError("expected --arm right|left");
  return f;
}

// Reads the numbers of one input line; a bad line is a ParseError naming line and column.
std::vector<double> numbers(const std::string& line, std::size_t no, std::size_t want, const char* what) {
  const auto words = hifes::detail::split_words(line);
  std::vector<double> v;
  for (const auto& w : words) {
    const auto d = hifes::detail::parse_decimal(w.text);
    if (!d) hifes::detail::fail_parse("<stdin>", no, w.column, "expected a finite number, found " + hifes::detail::quote(w.text));
    v.push_back(*d);
  }
  if (v.size() != want) {
    hifes::detail::fail_parse("<stdin>", no, 1, "expected " + std::to_string(want) + " numbers (" + what + "), found " + std::to_string(v.size()));
  }
  return v;
}

/// Calls @p f(line, line_number) for each non-blank line of standard input.
template <typename F>
void for_each_input_line(F&& f) {
  std::string line;
  const std::size_t max = hifes::input_limits::kinematics.max_line;
  hifes::LineStatus st;
  for (std::size_t no = 1; (st = hifes::read_line(std::cin, line, max)) != hifes::LineStatus::End; ++no) {
    if (st == hifes::LineStatus::TooLong)
      hifes::detail::fail_limit("<stdin>", no, max + 1, "expected a line of at most " + std::to_string(max) + " bytes, found a longer one");
    if (!hifes::detail::trim(line).empty()) f(line, no);
  }
}

int cmd_fk(Args& args) {
  const auto f = parse_arm_flags(args, false);
  const auto chain = hifes::aero_arm<double>(f.arm, f.tip);
  for_each_input_line([&](const std::string& line, std::size_t no) {
    const auto v = numbers(line, no, 8, "8 joint angles in radians");
    const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(v.data(), 8);
    if (!chain.within_limits(q)) hifes::detail::fail_parse("<stdin>", no, 1, "expected joints inside their limits");
    const auto T = chain.forward(q);
    Eigen::Quaterniond qt(T.linear());
    if (qt.w() < 0) qt.coeffs() *= -1;
    char buf[256];
    std::snprintf(buf, sizeof buf, "%.12f %.12f %.12f %.12f %.12f %.12f %.12f\n", T.translation().x(), T.translation().y(),
                  T.translation().z(), qt.w(), qt.x(), qt.y(), qt.z());
    std::cout << buf;
  });
  return 0;
}

int cmd_ik(Args& args) {
  const auto f = parse_arm_flags(args, true);
  const auto chain = hifes::aero_arm<double>(f.arm, f.tip);
  for_each_input_line([&](const std::string& line, std::size_t no) {
    const auto v = numbers(line, no, f.position_only ? 3 : 7, f.position_only ? "px py pz" : "px py pz qw qx qy qz");
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    if (!f.position_only) {
      const Eigen::Quaterniond qt(v[3], v[4], v[5], v[6]);
      if (std::abs(qt.norm() - 1.0) > 1e-6) {
        hifes::detail::fail_parse("<stdin>", no, 1, "expected a unit quaternion, found norm " + hifes::detail::format_number(qt.norm()));
      }
      T.linear() = qt.toRotationMatrix();
    }
    hifes::IkOptions opt;
    opt.position_only = f.position_only;
    const auto r = hifes::solve_ik(chain, T, Eigen::VectorXd::Zero(8), opt);
    std::cout << (r.ok() ? "ok" : "fail");
    char buf[64];
    for (int j = 0; j < 8; ++j) {
      std::snprintf(buf, sizeof buf, " %.12f", r.q[j]);
      std::cout << buf;
    }
    std::snprintf(buf, sizeof buf, " %.3e %.3e\n", r.position_error, r.rotation_error);
    std::cout << buf;
  });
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
    if (cmd == "observe") return cmd_observe(args);
    if (cmd == "states") return cmd_states(args);
    if (cmd == "simulate") return cmd_simulate(args);
    if (cmd == "reproduce") return cmd_reproduce(args);
    if (cmd == "plan") return cmd_plan(args);
    if (cmd == "validate") return cmd_validate(args);
    if (cmd == "fk") return cmd_fk(args);
    if (cmd == "ik") return cmd_ik(args);
    if (cmd == "render") return cmd_render(args);
    if (cmd == "track") return cmd_track(args);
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
    std::cerr << "hifes: cannot write standard output" << (errno ? std::string(": ") + std::strerror(errno) : std::string()) << '\n';
    return 2;
  }
  return code;
}

#ifndef HIFES_CLI_NO_MAIN
int main(int argc, char** argv) { return hifes_main(argc, argv); }
#endif
