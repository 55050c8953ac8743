// SPDX-License-Identifier: BSD-3-Clause
// Sizes that would exhaust memory are refused with a clear error before anything large is
// allocated; absurd parameters are refused where they are written. None ends in an
// out-of-memory kill or a hang.
#include "helpers.hpp"

#include <sstream>

using Catch::Matchers::Contains;

namespace {
std::string many_objects(std::size_t n) {
  std::ostringstream s;
  s << "# hifes-track 1\ntime,object,recognized,x,y,z\n";
  for (std::size_t k = 0; k < n; ++k) s << "0,o" << k << ",1," << 0.01 * static_cast<double>(k) << ",0,0.7\n";
  return s.str();
}
}  // namespace

TEST_CASE("an absurd or unknown # param is refused at its line and column", "[limits]") {
  const std::string head = "# hifes-track 1\n";
  const std::string rows = "time,object,recognized,x,y,z\n0,a,1,0,0,0\n";
  CHECK_THAT(test::parse_error(head + "# param d_near 1e300\n" + rows),
             Contains("t.csv:2:16: d_near must be in (0, 100] m"));
  CHECK_THAT(test::parse_error(head + "# param gap_max -5\n" + rows),
             Contains("t.csv:2:17: gap_max must be in [0, 60] s"));
  CHECK_THAT(test::parse_error(head + "# param warp_speed 9\n" + rows),
             Contains("t.csv:2:9: unknown parameter 'warp_speed'"));
  CHECK_THAT(test::parse_error(head + "# param v_thr 1e999\n" + rows),
             Contains("t.csv:2:15: expected a finite decimal number"));
}

TEST_CASE("10^4 objects: read, then refused for inference with the pair count", "[limits]") {
  const auto seq = test::parse(many_objects(10000));
  CHECK(seq.object_count() == 10000);
  CHECK_THROWS_WITH(hifes::observe(seq), Contains("expected at most 1048576 object pairs") &&
                                             Contains("10000 objects, 49995000 pairs"));
  // One more object is refused by the reader, at the row that names it.
  CHECK_THAT(test::parse_error(many_objects(10001)),
             Contains("t.csv:10003:") && Contains("at most 10000 objects"));
  // The largest that inference takes runs (1448 objects, one frame).
  const auto big = test::parse(many_objects(1448));
  CHECK_NOTHROW(hifes::check_inference_size(big.object_count(), big.frame_count()));
}

TEST_CASE("stored pairs x frames beyond the inference limit are refused before they are allocated",
          "[limits]") {
  // 1200 objects (719400 pairs), every one within d_near of every other, x 100 frames: every
  // pair is stored, 7.2e7 > 2^26 stored pair-frames. The gate is off: it would take such a
  // crowd for one object's blobs.
  std::vector<std::string> names;
  for (int k = 0; k < 1200; ++k) names.push_back("o" + std::to_string(k));
  hifes::TrackSequence<double> seq(names);
  std::vector<hifes::Observation<double>> frame;
  for (int k = 0; k < 1200; ++k) frame.push_back(hifes::Observation<double>::seen({0.00001 * k, 0.0, 0.7}));
  for (int n = 0; n < 100; ++n) seq.append_frame(0.1 * n, frame);
  hifes::ObserveOptions opt;
  opt.gate = false;
  CHECK_THROWS_WITH(hifes::observe(seq, opt), Contains("stored pairs x frames for inference") &&
                                                  Contains("found 719400 stored pairs x 100 frames"));
  CHECK_THROWS_AS(hifes::compute_raw_states(seq, hifes::Parameters{}), hifes::LimitError);
  // The same objects far apart store no pair: accepted (and no pair stored).
  std::vector<hifes::Observation<double>> apart;
  for (int k = 0; k < 1200; ++k) apart.push_back(hifes::Observation<double>::seen({0.5 * k, 0.0, 0.7}));
  hifes::TrackSequence<double> wide(names);
  for (int n = 0; n < 100; ++n) wide.append_frame(0.1 * n, apart);
  const auto st = hifes::compute_raw_states(wide, hifes::Parameters{});
  CHECK(st.stored_pair_count() == 0);
  CHECK(st.pair(3, 1100).distance[50] == hifes::Distance::Far);
  // Storing every pair (PairStorage::All) is refused at the same limit.
  CHECK_THROWS_AS(hifes::compute_raw_states(wide, hifes::Parameters{}, nullptr, {}, hifes::PairStorage::All),
                  hifes::LimitError);
}

TEST_CASE("stored pairs x frames: refused at the frame whose Near pairs go beyond, with the count by then",
          "[limits]") {
  // 500 objects x 900 frames, apart until frame 20, where objects 0..399 crowd together (79,800
  // pairs x 900 frames > 2^26); from frame 30 all 500 do (124,750 pairs). The refusal comes at
  // frame 20: the message counts the pairs found by then, not those the whole track would store.
  std::vector<std::string> names;
  for (int k = 0; k < 500; ++k) names.push_back("o" + std::to_string(k));
  // The track where object k at frame n stands in the crowd when crowded(n, k), else 0.5 m apart.
  const auto track = [&names](auto crowded) {
    hifes::TrackSequence<double> seq(names);
    std::vector<hifes::Observation<double>> frame(names.size());
    for (int n = 0; n < 900; ++n) {
      for (int k = 0; k < 500; ++k)
        frame[static_cast<std::size_t>(k)] =
            hifes::Observation<double>::seen({crowded(n, k) ? 0.00001 * k : 0.5 * k, 0.0, 0.7});
      seq.append_frame(0.1 * n, frame);
    }
    return seq;
  };
  CHECK_THROWS_WITH(
      hifes::compute_raw_states(track([](int n, int k) { return (n >= 20 && k < 400) || n >= 30; }),
                                hifes::Parameters{}),
      Contains("found 79800 stored pairs x 900 frames"));
  // Crowded only from frame 30 on, all 500 at once: the whole count.
  CHECK_THROWS_WITH(hifes::compute_raw_states(track([](int n, int) { return n >= 30; }), hifes::Parameters{}),
                    Contains("found 124750 stored pairs x 900 frames"));
}

TEST_CASE("objects x frames beyond the inference limit are refused, as arithmetic and at the reader",
          "[limits]") {
  using hifes::InferenceLimits;
  const std::size_t most = InferenceLimits::max_object_frames / 100;
  CHECK_NOTHROW(hifes::check_inference_size(100, most));
  CHECK_THROWS_WITH(hifes::check_inference_size(100, most + 1),
                    Contains("objects x frames for inference") &&
                        Contains("100 objects x " + std::to_string(most + 1) + " frames"));
  // 100 objects for an hour at 30 Hz (issue 17's long session) is within the limits.
  CHECK_NOTHROW(hifes::check_inference_size(100, 108000));
  CHECK_NOTHROW(hifes::check_inference_size(500, 18000));
}

TEST_CASE("observations beyond SequenceLimits are refused by append_frame, and the sequence is unchanged",
          "[limits]") {
  // 10^4 objects: 13421 frames fit in 2^27 observations; check the arithmetic, not the memory.
  CHECK(hifes::SequenceLimits::max_observations / hifes::SequenceLimits::max_objects == 13421);
  std::vector<std::string> names;
  for (int k = 0; k < 3; ++k) names.push_back("o" + std::to_string(k));
  hifes::TrackSequence<double> seq(names);
  CHECK_THROWS_WITH(seq.append_frame(0.0, {hifes::Observation<double>::unseen()}), Contains("3"));
  CHECK(seq.frame_count() == 0);
}

TEST_CASE("read_track within_inference_limits refuses at the first row of the frame that goes beyond",
          "[limits][io]") {
  // More objects than pairs allow (1449 objects make 1,049,076 pairs, more than 2^20): refused at the first
  // frame's first row, while without the option the whole file is read and observe() refuses it.
  const std::size_t n = 1448;
  hifes::TrackReadOptions opt;
  opt.within_inference_limits = true;
  {
    std::ostringstream text;
    text << "# hifes-track 1\ntime,object,recognized,x,y,z\n";
    for (std::size_t f = 0; f < 2; ++f)
      for (std::size_t k = 0; k < n + 1; ++k) text << f << ",o" << k << ",0,,,\n";
    std::istringstream whole(text.str());
    const auto seq = hifes::read_track(whole, "t.csv");
    CHECK(seq.frame_count() == 2);
    CHECK_THROWS_AS(hifes::observe(seq), hifes::LimitError);
  }
  // More objects than pairs allow: refused at the first frame's first row.
  std::ostringstream wide;
  wide << "# hifes-track 1\ntime,object,recognized,x,y,z\n";
  for (std::size_t k = 0; k < n + 1; ++k) wide << "0,o" << k << ",0,,,\n";
  std::istringstream wide_in(wide.str());
  CHECK_THROWS_WITH(hifes::read_track(wide_in, "w.csv", opt),
                    Contains("w.csv:3: expected at most 1048576 object pairs"));
}

TEST_CASE(
    "error texts: ParseError at a line, a column or the whole input, and message() without prefix or place",
    "[limits][errors]") {
  CHECK(std::string(hifes::ParseError("f", 3, 7, "m").what()) == "f:3:7: m");
  CHECK(std::string(hifes::ParseError("f", 3, 0, "m").what()) == "f:3: m");
  CHECK(std::string(hifes::ParseError("f", 0, 0, "m").what()) == "f: m");
  CHECK(hifes::ParseError("f", 3, 7, "m").message() == "m");
  const hifes::LimitError limit("f", 2, 1, "too big");
  const hifes::ParseError& as_parse = limit;  // a limit is located like every parse error
  CHECK(as_parse.line() == 2);
  try {
    hifes::Parameters p;
    p.set("d_near", -1.0);
    FAIL("a negative d_near was taken");
  } catch (const hifes::InvalidArgument& e) {
    CHECK_THAT(std::string(e.what()), Catch::Matchers::StartsWith("hifes::"));
    CHECK(e.message() == "d_near must be in (0, 100] m, got -1");
  }
}
