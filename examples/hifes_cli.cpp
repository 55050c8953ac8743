// SPDX-License-Identifier: BSD-3-Clause
// The `hifes` command-line program: observe a demonstration, print its state variables, or
// generate demonstrations. Exit codes: 0 success, 2 bad input or usage (message on stderr).
#include <hifes/hifes.hpp>
#include <hifes/report.hpp>
#include <hifes/sim/paper_tasks.hpp>
#include <hifes/sim/script_io.hpp>

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace {

constexpr const char* usage_text =
    "usage: hifes observe FILE.csv [--json] [--d-near M] [--v-thr MPS] [--e-a MPS] [--a M]\n"
    "                              [--v-window S] [--gap-max S] [--without K1,...,K5]\n"
    "       hifes states FILE.csv    print every frame's state variables after K1..K5\n"
    "       hifes simulate t1|t2|t3|t4|SCRIPT [--seed N] [--out FILE] [--truth]\n"
    "                              [--no-frame-out] [--dropout P] [--rate HZ] [--noise M]\n"
    "       hifes --version | --help\n"
    "FILE may be '-' for standard input. Flags override the file's '# param' lines.\n";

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

hifes::TrackSequence<double> read_input(const std::string& path) {
  if (path == "-") return hifes::read_track(std::cin, "<stdin>");
  return hifes::read_track_file(path);
}

int cmd_observe(Args& args) {
  std::optional<std::string> file;
  bool json = false;
  std::vector<std::pair<std::string, double>> overrides;
  hifes::KnowledgeSwitches rules;
  while (!args.empty()) {
    const std::string a = args.next("an argument");
    if (a == "--json") json = true;
    else if (a == "--d-near") overrides.emplace_back("d_near", args.number(a));
    else if (a == "--v-thr") overrides.emplace_back("v_thr", args.number(a));
    else if (a == "--e-a") overrides.emplace_back("e_a", args.number(a));
    else if (a == "--a" || a == "--a-disp") overrides.emplace_back("a_disp", args.number(a));
    else if (a == "--v-window") overrides.emplace_back("v_window", args.number(a));
    else if (a == "--gap-max") overrides.emplace_back("gap_max", args.number(a));
    else if (a == "--without") {
      std::stringstream ss(args.next("K1..K5 after --without"));
      std::string k;
      while (std::getline(ss, k, ',')) {
        if (k == "K1" || k == "k1") rules.k1 = false;
        else if (k == "K2" || k == "k2") rules.k2 = false;
        else if (k == "K3" || k == "k3") rules.k3 = false;
        else if (k == "K4" || k == "k4") rules.k4 = false;
        else if (k == "K5" || k == "k5") rules.k5 = false;
        else throw UsageError("expected K1..K5 after --without, got '" + k + "'");
      }
    } else if (a.size() > 1 && a[0] == '-') throw UsageError("unknown option '" + a + "' for observe");
    else if (file) throw UsageError("expected one FILE, got a second: '" + a + "'");
    else file = a;
  }
  if (!file) throw UsageError("observe needs a FILE");
  const auto seq = read_input(*file);
  hifes::ObserveOptions opt;
  opt.params = hifes::parameters_for(seq);
  for (const auto& [k, v] : overrides) opt.params.set(k, v);
  opt.rules = rules;
  const auto r = hifes::observe(seq, opt);
  if (json) hifes::write_json(std::cout, r);
  else hifes::write_text(std::cout, r);
  return 0;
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
    return s == hifes::Source::Observed ? std::string() : std::string("[") + hifes::to_string(s) + "]";
  };
  std::cout << "# time";
  for (const auto& n : r.objects) std::cout << " | " << n << ": recog move";
  for (const auto& p : st.pairs()) std::cout << " | " << r.objects[p.pair.first] << "~" << r.objects[p.pair.second] << ": dist comove hier";
  std::cout << "\n# [K1]..[K5] mark a value filled by that rule\n";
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

int cmd_simulate(Args& args) {
  const std::string what = args.next("t1..t4 or a SCRIPT after simulate");
  std::uint64_t seed = 1;
  std::optional<std::string> out;
  bool truth = false;
  hifes::sim::PaperTaskOptions popt;
  std::optional<double> dropout, rate, noise;
  while (!args.empty()) {
    const std::string a = args.next("an argument");
    if (a == "--seed") {
      const double d = args.number(a);
      if (d < 0 || d > 1e15 || d != static_cast<double>(static_cast<std::uint64_t>(d))) throw UsageError("expected a whole seed >= 0");
      seed = static_cast<std::uint64_t>(d);
    } else if (a == "--out") out = args.next("a FILE after --out");
    else if (a == "--truth") truth = true;
    else if (a == "--no-frame-out") popt.frame_out = false;
    else if (a == "--dropout") dropout = args.number(a);
    else if (a == "--rate") rate = args.number(a);
    else if (a == "--noise") noise = args.number(a);
    else throw UsageError("unknown option '" + a + "' for simulate");
  }
  hifes::sim::Script script;
  if (what.size() == 2 && (what[0] == 't' || what[0] == 'T') && what[1] >= '1' && what[1] <= '4') {
    script = hifes::sim::paper_task(what[1] - '0', popt);
  } else {
    script = hifes::sim::read_script_file(what);
    if (!popt.frame_out) script.tracker.frame_outs.clear();
  }
  if (dropout) script.tracker.dropout = *dropout;
  if (rate) script.tracker.rate_hz = *rate;
  if (noise) script.tracker.position_sigma = *noise;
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

}  // namespace

int main(int argc, char** argv) {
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
    throw UsageError("unknown command '" + cmd + "'");
  } catch (const UsageError& e) {
    std::cerr << "hifes: " << e.what() << '\n' << usage_text;
    return 2;
  } catch (const hifes::InvalidArgument& e) {
    std::cerr << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "hifes: internal error: " << e.what() << '\n';
    return 1;
  }
}
