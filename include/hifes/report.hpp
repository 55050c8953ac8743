// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Reports of an observation: the JSON object of `hifes observe --json`, and text for people.

#include <hifes/detail/text.hpp>
#include <hifes/observe.hpp>

#include <cstdio>
#include <ostream>
#include <string>
#include <string_view>

namespace hifes {

namespace detail {
inline std::string json_string(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          static const char* hex = "0123456789abcdef";
          out += "\\u00";
          out += hex[(c >> 4) & 15];
          out += hex[c & 15];
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}
/// Seconds with two decimals, for people.
inline std::string seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", t);
  return buf;
}
inline void json_list(std::ostream& out, const std::vector<std::string>& items) {
  out << '[';
  for (std::size_t i = 0; i < items.size(); ++i) out << (i ? ", " : "") << json_string(items[i]);
  out << ']';
}
}  // namespace detail

/// @brief Writes one JSON object: objects, events (type, object, other or null, time in seconds),
/// goals and usages (sorted PDDL strings, usages spelled without '?').
inline void write_json(std::ostream& out, const ObserveResult& r) {
  out << "{\"objects\": ";
  detail::json_list(out, r.objects);
  out << ", \"events\": [";
  for (std::size_t i = 0; i < r.events.size(); ++i) {
    const Event& e = r.events[i];
    out << (i ? ", " : "") << "{\"type\": \"" << to_string(e.type) << "\", \"object\": "
        << detail::json_string(r.objects[e.object]) << ", \"other\": "
        << (e.other ? detail::json_string(r.objects[*e.other]) : std::string("null"))
        << ", \"time\": " << detail::format_number(e.time) << "}";
  }
  out << "], \"goals\": ";
  detail::json_list(out, r.goal_strings());
  out << ", \"usages\": ";
  detail::json_list(out, r.usage_strings());
  out << "}\n";
}

/// @brief Writes the goals and usages for a person to read, with the paper's `as-mat?` spelling.
inline void write_text(std::ostream& out, const ObserveResult& r) {
  out << "objects: ";
  for (std::size_t i = 0; i < r.objects.size(); ++i) out << (i ? ", " : "") << r.objects[i];
  out << "\nframes: " << r.state.frame_count() << " (" << detail::seconds(r.state.states.times().front())
      << " s to " << detail::seconds(r.state.states.times().back()) << " s)\n";
  out << "events:\n";
  for (const auto& e : r.events) {
    if (e.type != EventType::Load && e.type != EventType::Box) continue;
    out << "  " << detail::seconds(e.time) << " s  " << r.objects[e.object]
        << (e.type == EventType::Load ? " put on " : " put into ") << r.objects[*e.other] << "\n";
  }
  out << "task goal:\n";
  for (const auto& g : r.goal_strings()) out << "  " << g << "\n";
  out << "object usages:\n";
  const auto u = r.usage_strings(true);
  if (u.empty()) out << "  (none)\n";
  for (const auto& s : u) out << "  " << s << "\n";
}

}  // namespace hifes
