// SPDX-License-Identifier: BSD-3-Clause
// hifes simulate, hifes render and hifes track.
#include "commands.hpp"

#include <hifes/perception/demo_render.hpp>
#include <hifes/perception/frame_dir.hpp>
#include <hifes/perception/picture.hpp>
#include <hifes/sim/demonstration.hpp>
#include <hifes/sim/paper_tasks.hpp>
#include <hifes/track/io.hpp>

#include <cmath>
#include <iostream>

namespace hifes_cli {

int cmd_render(Args& args) {
  const std::string what = args.next("t1..t4 or a SCRIPT after render");
  const std::string dir = args.next("a DIR after the script");
  std::uint64_t seed = 1;
  hifes::sim::PaperTaskOptions popt;
  hifes::perception::RenderOptions ro;
  int w = 320, h = 240;
  const auto size = [&] {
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
  };
  parse_flags(args, "render",
              {{"--seed", [&] { seed = parse_seed(args); }},
               {"--no-hands", [&] { ro.hands = false; }},
               {"--no-noise", [&] { ro.color_noise = 0.0, ro.depth_noise = 0.0; }},
               {"--no-frame-out", [&] { popt.frame_out = false; }},
               {"--size", size}});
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
  parse_flags(args, "track",
              {{"--out", [&] { out = args.next("a FILE after --out"); }},
               {"--svg", [&] { svg = args.next("a FILE after --svg"); }},
               {"--frame", [&] {
                  frame = static_cast<std::size_t>(
                      args.whole("--frame", 0, 1e9, "expected a frame index >= 0 after --frame"));
                }}});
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
  // The value of a flag that sets a script setting, in the setting's range (sim::setting_fault).
  const auto setting = [&args](std::optional<double>& to, const std::string& flag, const char* name) {
    return [&args, &to, flag, name] {
      to = args.number(flag);
      if (const auto fault = hifes::sim::setting_fault(name, *to)) throw UsageError(flag + ": " + *fault);
    };
  };
  parse_flags(args, "simulate",
              {{"--seed", [&] { seed = parse_seed(args); }},
               {"--out", [&] { out = args.next("a FILE after --out"); }},
               {"--truth", [&] { truth = true; }},
               {"--no-frame-out", [&] { popt.frame_out = false; }},
               {"--dropout", setting(dropout, "--dropout", "dropout")},
               {"--rate", setting(rate, "--rate", "rate")},
               {"--noise", setting(noise, "--noise", "noise")}});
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

}  // namespace hifes_cli
