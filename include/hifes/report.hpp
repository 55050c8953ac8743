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
    bool over = false;
    for (const auto& rel : r.task.relations) over |= rel.covered && rel.start_frame == e.frame && rel.carrier == e.object;
    out << "  " << detail::seconds(e.time) << " s  " << r.objects[e.object]
        << (over ? " put over " : e.type == EventType::Load ? " put on " : " put into ") << r.objects[*e.other] << "\n";
  }
  if (!r.gate.dropped.empty()) {
    out << "dropped by the detection gate: " << r.gate.dropped.size() << "\n";
    for (const auto& d : r.gate.dropped) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "(%.3f, %.3f, %.3f)", d.position.x(), d.position.y(), d.position.z());
      out << "  " << detail::seconds(d.time) << " s  " << r.objects[d.object] << " at " << buf << ": " << to_string(d.rule) << "\n";
    }
  }
  out << "task goal:\n";
  for (const auto& g : r.goal_strings()) out << "  " << g << "\n";
  out << "object usages:\n";
  const auto u = r.usage_strings(true);
  if (u.empty()) out << "  (none)\n";
  for (const auto& s : u) out << "  " << s << "\n";
}

namespace detail {
inline std::string at_frame(const ObserveResult& r, std::size_t n) {
  return "frame " + std::to_string(n) + " (" + seconds(r.state.states.time(n)) + " s)";
}
template <typename V>
std::string valued(const Timeline<V>& t, std::size_t n) {
  const std::string v = to_string(t[n]);
  return v == "Unknown" ? v + " (no rule filled it)" : v + " (" + to_string(t.source(n)) + ")";
}
inline std::string valued(const Timeline<Hierarchy>& t, std::size_t n, const std::vector<std::string>& names) {
  const Hierarchy h = t[n];
  return std::string(h.is_one_way() ? "One-way(" + names[h.front] + ")" : to_string(h.kind)) + " (" + to_string(t.source(n)) + ")";
}
}  // namespace detail

/// @brief Writes, for each goal and usage, the chain of evidence: the event, its frame and time,
/// the state values it rests on, and for each filled value the rule that filled it.
inline void write_explanation(std::ostream& out, const ObserveResult& r) {
  using detail::at_frame;
  using detail::valued;
  const auto& st = r.state.states;
  const auto& names = r.objects;
  const auto relation_evidence = [&](const Relation& rel, const char* indent) {
    const std::size_t n = rel.start_frame;
    const ObjectIndex k = rel.object, j = rel.carrier;
    const auto& p = st.pair(k, j);
    // The object that stopped: k, or for a container moved over k, the container j.
    const ObjectIndex mover = rel.covered ? j : k;
    if (rel.covered) {
      char rise[32];
      std::snprintf(rise, sizeof rise, "%.3f", rel.rise);
      out << indent << "LOAD (Eq. 2) of " << names[j] << " onto " << names[k] << " at " << at_frame(r, n) << ", but " << names[j]
          << " rests " << rise << " m above where it rested before (less than cover_rise): it was moved over " << names[k] << "\n";
    } else {
      out << indent << (rel.kind == RelationKind::On ? "LOAD (Eq. 2): " : "BOX (Eq. 3): ") << names[k] << " stops at " << at_frame(r, n)
          << (rel.kind == RelationKind::On ? " on " : " in ") << names[j] << "\n";
    }
    out << indent << "  s_M(" << names[mover] << "): " << valued(st.object(mover).movement, n - 1) << " at frame " << n - 1 << ", "
        << valued(st.object(mover).movement, n) << " at frame " << n << "\n";
    out << indent << "  S_D(" << names[k] << ", " << names[j] << ") = " << valued(p.distance, n) << "\n";
    out << indent << "  S_H = " << valued(p.hierarchy, n, names)
        << (rel.covered ? ": it hides " + names[k] : rel.kind == RelationKind::On ? ": it hides the other" : ": the other hides it") << "\n";
    if (!rel.covered) {
      out << indent << "  S_C at frame " << n - 1 << " = " << valued(p.co_movement, n - 1) << ", not Yes: not carried in together\n";
    }
    if (rel.end_frame) {
      out << indent << "  ended at " << at_frame(r, *rel.end_frame) << ": " << names[k] << " moved on its own\n";
    } else {
      out << indent << "  held to the end: " << names[k] << " never moved on its own afterwards\n";
    }
  };
  const std::size_t last = st.frame_count() - 1;
  out << "knowledge: " << r.knowledge.rounds << " rounds; values filled by K1 " << r.knowledge.filled[0] << ", K2 " << r.knowledge.filled[1]
      << ", K3 " << r.knowledge.filled[2] << ", K4 " << r.knowledge.filled[3] << ", K5 " << r.knowledge.filled[4]
      << ", K6 " << r.knowledge.filled[5] << ", bridge " << r.knowledge.filled[6] << ", held " << r.knowledge.filled[7] << "\n";
  if (!r.gate.dropped.empty()) {
    out << "detection gate: dropped " << r.gate.dropped.size() << " detections before inference:";
    for (const auto& d : r.gate.dropped) {
      out << " " << names[d.object] << " at frame " << d.frame << " (" << to_string(d.rule) << ")";
    }
    out << "\n";
  }
  for (const auto& g : r.task.goals) {
    const ObjectIndex k = g.object;
    if (g.kind == GoalKind::At) {
      const Eigen::Vector3d e = r.state.estimate[k][last];
      char buf[96];
      std::snprintf(buf, sizeof buf, "(%.3f, %.3f, %.3f) m", e.x(), e.y(), e.z());
      out << "(at " << names[k] << " " << g.place << ")\n  where it is at the end, " << at_frame(r, last) << ": " << buf << ", inside "
          << g.place << "\n";
      if (st.object(k).recognizability[last] == Recognizability::Rec) {
        out << "  seen there (observed)\n";
      } else if (r.state.occluder[k][last] != no_object) {
        out << "  not seen: hidden by " << names[r.state.occluder[k][last]] << " ("
            << to_string(st.pair(k, r.state.occluder[k][last]).hierarchy.source(last))
            << "), so at its occluder's position plus the offset they had (A3)\n";
      } else {
        out << "  not seen: at its last estimated position\n";
      }
    } else {
      out << "(" << (g.kind == GoalKind::On ? "on " : "in ") << names[k] << " " << names[*g.other] << ")\n";
      relation_evidence(r.task.relations[*g.relation], "  ");
    }
  }
  for (const auto& u : r.task.usages) {
    const auto& rel = r.task.relations[u.relation];
    out << "(" << to_string(u.kind) << "? " << names[u.object] << ")\n";
    if (u.kind == UsageKind::Mat || u.kind == UsageKind::Storage) {
      relation_evidence(rel, "  ");
    } else {
      const std::size_t n = u.frame;
      out << "  carried " << names[rel.object] << (rel.kind == RelationKind::On ? " on it" : " in it") << " from " << at_frame(r, n) << "\n";
      out << "  s_M(" << names[u.object] << ") = " << valued(st.object(u.object).movement, n) << ", S_C(" << names[rel.object] << ", "
          << names[u.object] << ") = " << valued(st.pair(rel.object, u.object).co_movement, n) << "\n";
    }
  }
}

}  // namespace hifes
