// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The state table of an observation: the five state variables of every object and pair
/// at every frame, each value marked with the rule that filled it (`hifes states`).

#include <hifes/detail/extern_template.hpp>
#include <hifes/detail/text.hpp>
#include <hifes/infer/observe.hpp>

#include <ostream>
#include <string>
#include <vector>

namespace hifes {

/// @brief Writes the state table of @p r: a header line naming the columns ("# time | cup: recog
/// move | ... | cup~tray: dist comove hier"), a legend line, then one line per frame: its time,
/// then per object its recognizability and movement, per pair its distance, co-movement and
/// visual hierarchy (with the front object in parentheses when one-way). A value filled by a rule
/// is followed by the rule in brackets, "Moving[K1]"; observed and unknown values have no mark.
HIFES_INLINE void write_state_table(std::ostream& out, const ObserveResult& r)
#if HIFES_BODIES
{
  const auto& st = r.state.states;
  const auto mark = [](Source s) {
    return s == Source::Observed || s == Source::Unknown ? std::string()
                                                         : std::string("[") + to_string(s) + "]";
  };
  out << "# time";
  for (const auto& n : r.objects) out << " | " << n << ": recog move";
  // Every pair, stored or derived (StateSet::pair_at()).
  std::vector<PairView> pairs;
  pairs.reserve(st.pair_count());
  for (std::size_t i = 0; i < st.pair_count(); ++i) pairs.push_back(st.pair_at(i));
  for (const auto& p : pairs)
    out << " | " << r.objects[p.pair.first] << "~" << r.objects[p.pair.second] << ": dist comove hier";
  out << "\n# [K1]..[K6] mark a value filled by that rule\n";
  for (std::size_t n = 0; n < st.frame_count(); ++n) {
    out << detail::format_number(st.time(n));
    for (const auto& o : st.objects()) {
      out << " | " << to_string(o.recognizability[n]) << ' ' << to_string(o.movement[n])
          << mark(o.movement.source(n));
    }
    for (const auto& p : pairs) {
      const auto h = p.hierarchy[n];
      out << " | " << to_string(p.distance[n]) << mark(p.distance.source(n)) << ' '
          << to_string(p.co_movement[n]) << mark(p.co_movement.source(n)) << ' ' << to_string(h.kind)
          << (h.is_one_way() ? "(" + r.objects[h.front] + ")" : "") << mark(p.hierarchy.source(n));
    }
    out << '\n';
  }
}
#else
    ;
#endif

}  // namespace hifes
