// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the command-line parsing of `hifes`. The input's lines up to the first empty
// line are the arguments (at most 16, each at most 64 bytes); the rest is standard input. An
// argument that is not an option, a number or a word the program knows becomes "-", so the
// fuzzer never opens or writes arbitrary files. An internal error (an exception that is not a
// usage, input or limit error; counted by the program, since the input's own text may say
// "internal error") or a status outside 0-3 is a bug.
#include "hifes_cli.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <set>
#include <sstream>
#include <streambuf>
#include <string>
#include <vector>

namespace {
struct NullBuf : std::streambuf {
  int overflow(int c) override { return c; }
};
bool plain_word(const std::string& a) {
  static const std::set<std::string> words = {
      "observe", "states", "simulate", "reproduce", "plan", "validate", "fk",    "ik",  "t1",
      "t2",      "t3",     "t4",       "right",     "left", "hand",     "grasp", "help"};
  if (words.count(a)) return true;
  char* end = nullptr;
  (void)std::strtod(a.c_str(), &end);
  return !a.empty() && end == a.c_str() + a.size();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static NullBuf null;
  static std::streambuf* const out = std::cout.rdbuf(&null);
  static std::streambuf* const err = std::cerr.rdbuf(&null);
  (void)out, (void)err;
  const int internal_before = hifes_internal_errors();
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto blank = text.find("\n\n");
  const std::string head = text.substr(0, blank),
                    body = blank == std::string::npos ? "" : text.substr(blank + 2);
  std::vector<std::string> args{"hifes"};
  for (std::size_t a = 0; a <= head.size() && args.size() <= 16;) {
    std::size_t b = head.find('\n', a);
    if (b == std::string::npos) b = head.size();
    std::string w = head.substr(a, std::min<std::size_t>(b - a, 64));
    if (w.find('\0') != std::string::npos) w = "-";
    if (!(w.size() > 1 && w[0] == '-' && w.find('/') == std::string::npos) && !plain_word(w) &&
        w.find(',') == std::string::npos)
      w = "-";
    if (w.find('/') != std::string::npos) w = "-";
    args.push_back(w);
    a = b + 1;
  }
  // "--out" and "--svg" write files: keep them, but only to "-" is allowed above; drop them.
  for (std::size_t i = 1; i < args.size(); ++i) {
    if (args[i] == "--out" || args[i] == "--svg") args[i] = "--json";
  }
  std::istringstream in(body);
  std::streambuf* const old_in = std::cin.rdbuf(in.rdbuf());
  std::cin.clear();
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  const int code = hifes_main(static_cast<int>(argv.size()), argv.data());
  std::cin.rdbuf(old_in);
  if (code < 0 || code > 3 || hifes_internal_errors() != internal_before) std::abort();
  return 0;
}
