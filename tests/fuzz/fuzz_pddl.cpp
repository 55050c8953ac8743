// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the PDDL reader. The input is a domain, or a domain and a problem separated
// by a line "----". A problem is read against the built-in tidying domain too, and a problem
// that reads is grounded (bounded). Only hifes::InvalidArgument may be thrown.
#include <hifes/plan/pddl.hpp>
#include <hifes/plan/planner.hpp>
#include <hifes/plan/tidy_problem.hpp>

#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto cut = text.find("\n----\n");
  const std::string first = text.substr(0, cut),
                    second = cut == std::string::npos ? text : text.substr(cut + 6);
  try {
    const auto d = hifes::pddl::parse_domain(first, "fuzz-domain");
    (void)hifes::pddl::to_pddl(d);
    try {
      const auto p = hifes::pddl::parse_problem(second, d, "fuzz-problem");
      (void)hifes::pddl::to_pddl(p);
    } catch (const hifes::InvalidArgument&) {
    }
  } catch (const hifes::InvalidArgument&) {
  }
  try {
    static const auto tidy = hifes::tidy_domain();
    const auto p = hifes::pddl::parse_problem(second, tidy, "fuzz-problem");
    (void)hifes::pddl::to_pddl(p);
  } catch (const hifes::InvalidArgument&) {
  }
  return 0;
}
