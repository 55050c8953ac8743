// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the track reader, read whole and read live (the same track or both refused),
// then (for small sequences) the whole observation and the online observer's. Any
// exception other than hifes::InvalidArgument (ParseError is one) is a bug, as is any crash,
// sanitizer report, hang or leak.
#include <hifes/infer.hpp>
#include <hifes/report.hpp>
#include <hifes/sim.hpp>
#include <hifes/track.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <string>

namespace {
// The same text read live (read_track_frames(): line by line, frames handed on as they complete),
// collected into a sequence; nullopt where it is refused.
std::optional<hifes::TrackSequence<double>> read_live(const std::string& text) {
  std::istringstream in(text);
  std::optional<hifes::TrackSequence<double>> seq;
  try {
    const auto header =
        hifes::read_track_frames<double>(in, "fuzz.csv",
                                         [&](const hifes::TrackSequence<double>& h, double t,
                                             const std::vector<hifes::Observation<double>>& f) {
                                           if (!seq) seq = h.header();
                                           seq->append_frame(t, f);
                                         });
    (void)header;
  } catch (const hifes::InvalidArgument&) {
    return std::nullopt;
  }
  return seq;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::istringstream in(text);
  std::optional<hifes::TrackSequence<double>> whole;
  try {
    whole = hifes::read_track(in, "fuzz.csv");
  } catch (const hifes::InvalidArgument&) {
  }
  // Read live or whole, the same track or both refused.
  const auto live = read_live(text);
  if (live.has_value() != whole.has_value() || (live && !(*live == *whole))) std::abort();
  if (!whole) return 0;
  const auto& seq = *whole;
  try {
    if (seq.frame_count() * seq.object_count() <= 2000) {
      const auto r = hifes::observe(seq, {hifes::parameters_for(seq), {}});
      std::ostringstream out;
      hifes::write_track(out, seq);
      std::istringstream back(out.str());
      if (!(hifes::read_track(back, "round-trip") == seq)) std::abort();  // what is written reads back
      (void)r.goal_strings();
      if (seq.frame_count() * seq.object_count() <= 400) {
        // Streamed: every event reported once, and at the end observe()'s result.
        hifes::Observer<double> obs(seq.header());
        for (const auto frame : seq) (void)obs.push(frame.time(), {frame.begin(), frame.end()});
        (void)obs.finish();
        if (!(obs.result().events == r.events) || obs.events().size() != r.events.size()) std::abort();
        for (const auto& c : obs.events()) {
          if (std::find(r.events.begin(), r.events.end(), c.event) == r.events.end()) std::abort();
        }
      }
    }
  } catch (const hifes::InvalidArgument&) {
  }
  return 0;
}
