// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Reports of an observation: the JSON object of `hifes observe --json`, and text for people.

#include <hifes/detail/extern_template.hpp>
#include <hifes/detail/text.hpp>
#include <hifes/infer/observe.hpp>
#include <hifes/infer/observer.hpp>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>

namespace hifes {

namespace detail {
HIFES_INLINE std::string json_string(std::string_view s)
#if HIFES_BODIES
{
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
#else
    ;
#endif
/// Seconds with two decimals, for people.
HIFES_INLINE std::string seconds(double t)
#if HIFES_BODIES
{
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", t);
  return buf;
}
#else
    ;
#endif
HIFES_INLINE void json_list(std::ostream& out, const std::vector<std::string>& items)
#if HIFES_BODIES
{
  out << '[';
  for (std::size_t i = 0; i < items.size(); ++i) out << (i ? ", " : "") << json_string(items[i]);
  out << ']';
}
#else
    ;
#endif
}  // namespace detail

/// @brief Writes one JSON object, format "hifes-observe-2" (docs/json.md): objects, events (type,
/// object, other or null, time in seconds), goals and usages (sorted PDDL strings, usages spelled
/// without '?'), relations (object, other, kind on/in, start and end times, holding at the end or
/// ended, covered, transient, initial), initial (facts that held at the first frame), dropped
/// (the gate's drops: object, frame, time, rule) and warnings (code, message, object, frame,
/// time; null where they do not apply).
HIFES_INLINE void write_json(std::ostream& out, const ObserveResult& r)
#if HIFES_BODIES
{
  const auto num = [](double v) { return detail::format_number(v); };
  const auto name_or_null = [&](const std::optional<std::size_t>& k) {
    return k ? detail::json_string(r.objects[*k]) : std::string("null");
  };
  const auto& st = r.state.states;
  out << "{\"format\": \"hifes-observe-2\", \"objects\": ";
  detail::json_list(out, r.objects);
  out << ", \"events\": [";
  for (std::size_t i = 0; i < r.events.size(); ++i) {
    const Event& e = r.events[i];
    out << (i ? ", " : "") << "{\"type\": \"" << to_string(e.type)
        << "\", \"object\": " << detail::json_string(r.objects[e.object])
        << ", \"other\": " << name_or_null(e.other) << ", \"time\": " << num(e.time) << "}";
  }
  out << "], \"goals\": ";
  detail::json_list(out, r.goal_strings());
  out << ", \"usages\": ";
  detail::json_list(out, r.usage_strings());
  out << ", \"relations\": [";
  std::vector<std::string> initial;
  for (std::size_t i = 0; i < r.task.relations.size(); ++i) {
    const Relation& rel = r.task.relations[i];
    const char* kind = rel.kind == RelationKind::On ? "on" : "in";
    out << (i ? ", " : "") << "{\"object\": " << detail::json_string(r.objects[rel.object])
        << ", \"other\": " << detail::json_string(r.objects[rel.carrier]) << ", \"kind\": \"" << kind
        << "\", \"start\": " << num(st.time(rel.start_frame))
        << ", \"end\": " << (rel.end_frame ? num(st.time(*rel.end_frame)) : std::string("null"))
        << ", \"holding\": " << (rel.end_frame ? "false" : "true")
        << ", \"covered\": " << (rel.covered ? "true" : "false")
        << ", \"transient\": " << (rel.transient ? "true" : "false")
        << ", \"initial\": " << (rel.initial ? "true" : "false") << "}";
    if (rel.initial)
      initial.push_back(std::string("(") + kind + " " + r.objects[rel.object] + " " + r.objects[rel.carrier] +
                        ")");
  }
  std::sort(initial.begin(), initial.end());
  out << "], \"initial\": ";
  detail::json_list(out, initial);
  out << ", \"dropped\": [";
  for (std::size_t i = 0; i < r.gate.dropped.size(); ++i) {
    const auto& d = r.gate.dropped[i];
    out << (i ? ", " : "") << "{\"object\": " << detail::json_string(r.objects[d.object])
        << ", \"frame\": " << d.frame << ", \"time\": " << num(d.time) << ", \"rule\": \""
        << to_string(d.rule) << "\"}";
  }
  out << "], \"warnings\": [";
  for (std::size_t i = 0; i < r.warnings.size(); ++i) {
    const auto& w = r.warnings[i];
    out << (i ? ", " : "") << "{\"code\": \"" << to_string(w.code)
        << "\", \"message\": " << detail::json_string(w.message) << ", \"object\": " << name_or_null(w.object)
        << ", \"frame\": " << (w.frame ? std::to_string(*w.frame) : std::string("null"))
        << ", \"time\": " << (w.time ? num(*w.time) : std::string("null")) << "}";
  }
  out << "]}\n";
}
#else
    ;
#endif

/// @brief Writes one event of an Observer as one line of JSON, format "hifes-event-1"
/// (docs/json.md): type, object, other or null, frame, time, and the frame and time at which it
/// became certain. @p objects are the object names (Observer::track().object_names()).
HIFES_INLINE void write_json_event(std::ostream& out, const std::vector<std::string>& objects,
                                   const CertainEvent& c)
#if HIFES_BODIES
{
  const Event& e = c.event;
  out << "{\"format\": \"hifes-event-1\", \"type\": \"" << to_string(e.type)
      << "\", \"object\": " << detail::json_string(objects.at(e.object))
      << ", \"other\": " << (e.other ? detail::json_string(objects.at(*e.other)) : std::string("null"))
      << ", \"frame\": " << e.frame << ", \"time\": " << detail::format_number(e.time)
      << ", \"certain_frame\": " << c.certain_at
      << ", \"certain_time\": " << detail::format_number(c.certain_time) << "}\n";
}
#else
    ;
#endif

/// @brief Writes what the last Observer::push() or finish() made certain (Observer::changes()),
/// one line of JSON each (docs/json.md): the events ("hifes-event-1"), each relation begun and
/// each ended ("hifes-relation-1"), each usage ("hifes-usage-1"), and the goals when they changed
/// ("hifes-goals-1").
template <typename Scalar>
void write_json_changes(std::ostream& out, const Observer<Scalar>& obs) {
  const auto& names = obs.track().object_names();
  const auto& ch = obs.changes();
  const auto time = [&](std::size_t n) {
    return detail::format_number(static_cast<double>(obs.track().time(n)));
  };
  const auto certain = [&](std::size_t frame, double t) {
    return ", \"certain_frame\": " + std::to_string(frame) +
           ", \"certain_time\": " + detail::format_number(t) + "}\n";
  };
  for (const auto& c : ch.events) write_json_event(out, names, c);
  const auto relation = [&](std::size_t i, bool ended) {
    const CertainRelation& c = obs.relations().at(i);
    const Relation& r = c.relation;
    const bool end = ended && r.end_frame.has_value();
    out << "{\"format\": \"hifes-relation-1\", \"change\": \"" << (ended ? "ends" : "begins")
        << "\", \"relation\": \"" << (r.kind == RelationKind::On ? "on" : "in")
        << "\", \"object\": " << detail::json_string(names.at(r.object))
        << ", \"carrier\": " << detail::json_string(names.at(r.carrier))
        << ", \"start_frame\": " << r.start_frame << ", \"start_time\": " << time(r.start_frame)
        << ", \"end_frame\": " << (end ? std::to_string(*r.end_frame) : std::string("null"))
        << ", \"end_time\": " << (end ? time(*r.end_frame) : std::string("null"))
        << ", \"covered\": " << (r.covered ? "true" : "false")
        << ", \"initial\": " << (r.initial ? "true" : "false")
        << certain(ended ? c.ended_at : c.certain_at, ended ? c.ended_time : c.certain_time);
  };
  for (const std::size_t i : ch.relations_begun) relation(i, false);
  for (const std::size_t i : ch.relations_ended) relation(i, true);
  for (const std::size_t i : ch.usages) {
    const CertainUsage& u = obs.usages().at(i);
    out << "{\"format\": \"hifes-usage-1\", \"usage\": \"" << to_string(u.usage.kind)
        << "\", \"object\": " << detail::json_string(names.at(u.usage.object))
        << ", \"frame\": " << u.usage.frame << ", \"time\": " << time(u.usage.frame)
        << certain(u.certain_at, u.certain_time);
  }
  if (ch.goals && obs.goal_frame()) {
    const std::size_t g = *obs.goal_frame();
    out << "{\"format\": \"hifes-goals-1\", \"frame\": " << g << ", \"time\": " << time(g) << ", \"goals\": ";
    detail::json_list(out, goal_strings(names, obs.goals()));
    const std::size_t last = obs.track().frame_count() - 1;
    out << certain(last, static_cast<double>(obs.track().time(last)));
  }
}

/// @brief Writes the goals and usages for a person to read, with the paper's `as-mat?` spelling.
HIFES_INLINE void write_text(std::ostream& out, const ObserveResult& r)
#if HIFES_BODIES
{
  out << "objects: ";
  for (std::size_t i = 0; i < r.objects.size(); ++i) out << (i ? ", " : "") << r.objects[i];
  out << "\nframes: " << r.state.frame_count() << " (" << detail::seconds(r.state.states.times().front())
      << " s to " << detail::seconds(r.state.states.times().back()) << " s)\n";
  out << "events:\n";
  for (const auto& e : r.events) {
    if (e.type != EventType::Load && e.type != EventType::Box) continue;
    bool over = false;
    for (const auto& rel : r.task.relations)
      over |= rel.covered && rel.start_frame == e.frame && rel.carrier == e.object;
    out << "  " << detail::seconds(e.time) << " s  " << r.objects[e.object]
        << (over                        ? " put over "
            : e.type == EventType::Load ? " put on "
                                        : " put into ")
        << r.objects[*e.other] << "\n";
  }
  if (!r.gate.dropped.empty()) {
    out << "dropped by the detection gate: " << r.gate.dropped.size() << "\n";
    for (const auto& d : r.gate.dropped) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "(%.3f, %.3f, %.3f)", d.position.x(), d.position.y(), d.position.z());
      out << "  " << detail::seconds(d.time) << " s  " << r.objects[d.object] << " at " << buf << ": "
          << to_string(d.rule) << "\n";
    }
  }
  if (!r.warnings.empty()) {
    out << "warnings:\n";
    for (const auto& w : r.warnings) out << "  " << to_string(w.code) << ": " << w.message << "\n";
  }
  out << "task goal:\n";
  for (const auto& g : r.goal_strings()) out << "  " << g << "\n";
  out << "object usages:\n";
  const auto u = r.usage_strings(true);
  if (u.empty()) out << "  (none)\n";
  for (const auto& s : u) out << "  " << s << "\n";
}
#else
    ;
#endif

namespace detail {
inline std::string at_frame(const ObserveResult& r, std::size_t n) {
  return "frame " + std::to_string(n) + " (" + seconds(r.state.states.time(n)) + " s)";
}
// A value and its source, of a Timeline or a PairTimelineView.
template <typename T>
std::string valued(const T& t, std::size_t n) {
  const std::string v = to_string(t[n]);
  return v == "Unknown" ? v + " (no rule filled it)" : v + " (" + to_string(t.source(n)) + ")";
}
HIFES_INLINE std::string valued(const PairTimelineView<Hierarchy>& t, std::size_t n,
                                const std::vector<std::string>& names)
#if HIFES_BODIES
{
  const Hierarchy h = t[n];
  return std::string(h.is_one_way() ? "One-way(" + names[h.front] + ")" : to_string(h.kind)) + " (" +
         to_string(t.source(n)) + ")";
}
#else
    ;
#endif

// The evidence of a relation: the event (Eq. 2 or 3, or a cover) and the state variables that
// made it, then how it ended.
HIFES_INLINE void write_relation_evidence(std::ostream& out, const ObserveResult& r, const Relation& rel,
                                          const char* indent)
#if HIFES_BODIES
{
  const auto& st = r.state.states;
  const auto& names = r.objects;
  const std::size_t n = rel.start_frame;
  const ObjectIndex k = rel.object, j = rel.carrier;
  const auto& p = st.pair(k, j);
  // The object that stopped: k, or for a container moved over k, the container j.
  const ObjectIndex mover = rel.covered ? j : k;
  if (rel.covered) {
    char rise[32];
    std::snprintf(rise, sizeof rise, "%.3f", rel.rise);
    out << indent << "LOAD (Eq. 2) of " << names[j] << " onto " << names[k] << " at " << at_frame(r, n)
        << ", but " << names[j] << " rests " << rise
        << " m above where it rested before (less than cover_rise): it was moved over " << names[k] << "\n";
  } else {
    out << indent << (rel.kind == RelationKind::On ? "LOAD (Eq. 2): " : "BOX (Eq. 3): ") << names[k]
        << " stops at " << at_frame(r, n) << (rel.kind == RelationKind::On ? " on " : " in ") << names[j]
        << "\n";
  }
  out << indent << "  s_M(" << names[mover] << "): " << valued(st.object(mover).movement, n - 1)
      << " at frame " << n - 1 << ", " << valued(st.object(mover).movement, n) << " at frame " << n << "\n";
  out << indent << "  S_D(" << names[k] << ", " << names[j] << ") = " << valued(p.distance, n) << "\n";
  out << indent << "  S_H = " << valued(p.hierarchy, n, names)
      << (rel.covered                    ? ": it hides " + names[k]
          : rel.kind == RelationKind::On ? ": it hides the other"
                                         : ": the other hides it")
      << "\n";
  if (!rel.covered) {
    out << indent << "  S_C at frame " << n - 1 << " = " << valued(p.co_movement, n - 1)
        << ", not Yes: not carried in together\n";
  }
  if (rel.end_frame) {
    out << indent << "  ended at " << at_frame(r, *rel.end_frame) << ": " << names[k]
        << " moved on its own\n";
  } else {
    out << indent << "  held to the end: " << names[k] << " never moved on its own afterwards\n";
  }
}
#else
    ;
#endif

// Where object k is at the end, for its (at k place) goal, and how that is known.
HIFES_INLINE void write_at_evidence(std::ostream& out, const ObserveResult& r, const Goal& g)
#if HIFES_BODIES
{
  const auto& st = r.state.states;
  const auto& names = r.objects;
  const std::size_t last = st.frame_count() - 1;
  const ObjectIndex k = g.object;
  const Eigen::Vector3d e = r.state.estimate(k, last);
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.3f, %.3f, %.3f) m", e.x(), e.y(), e.z());
  out << "(at " << names[k] << " " << g.place << ")\n  where it is at the end, " << at_frame(r, last) << ": "
      << buf << ", inside " << g.place << "\n";
  if (st.object(k).recognizability[last] == Recognizability::Rec) {
    out << "  seen there (observed)\n";
  } else if (r.state.occluder[k][last] != no_object) {
    out << "  not seen: hidden by " << names[r.state.occluder[k][last]] << " ("
        << to_string(st.pair(k, r.state.occluder[k][last]).hierarchy.source(last))
        << "), so at its occluder's position plus the offset they had (A3)\n";
  } else {
    out << "  not seen: at its last estimated position\n";
  }
}
#else
    ;
#endif
}  // namespace detail

/// @brief Writes, for each goal and usage, the chain of evidence: the event, its frame and time,
/// the state values it rests on, and for each filled value the rule that filled it.
HIFES_INLINE void write_explanation(std::ostream& out, const ObserveResult& r)
#if HIFES_BODIES
{
  using detail::at_frame;
  using detail::valued;
  const auto& st = r.state.states;
  const auto& names = r.objects;
  for (const auto& w : r.warnings) out << "warning: " << to_string(w.code) << ": " << w.message << "\n";
  out << "knowledge: " << r.knowledge.rounds << " rounds; values filled by K1 " << r.knowledge.filled[0]
      << ", K2 " << r.knowledge.filled[1] << ", K3 " << r.knowledge.filled[2] << ", K4 "
      << r.knowledge.filled[3] << ", K5 " << r.knowledge.filled[4] << ", K6 " << r.knowledge.filled[5]
      << ", bridge " << r.knowledge.filled[6] << ", held " << r.knowledge.filled[7] << "\n";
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
      detail::write_at_evidence(out, r, g);
    } else {
      out << "(" << (g.kind == GoalKind::On ? "on " : "in ") << names[k] << " " << names[*g.other] << ")\n";
      detail::write_relation_evidence(out, r, r.task.relations[*g.relation], "  ");
    }
  }
  for (const auto& u : r.task.usages) {
    const auto& rel = r.task.relations[u.relation];
    out << "(" << to_string(u.kind) << "? " << names[u.object] << ")\n";
    if (u.kind == UsageKind::Mat || u.kind == UsageKind::Storage) {
      detail::write_relation_evidence(out, r, rel, "  ");
    } else {
      const std::size_t n = u.frame;
      out << "  carried " << names[rel.object] << (rel.kind == RelationKind::On ? " on it" : " in it")
          << " from " << at_frame(r, n) << "\n";
      out << "  s_M(" << names[u.object] << ") = " << valued(st.object(u.object).movement, n) << ", S_C("
          << names[rel.object] << ", " << names[u.object]
          << ") = " << valued(st.pair(rel.object, u.object).co_movement, n) << "\n";
    }
  }
}
#else
    ;
#endif

namespace detail {
// What `--why` asks: the predicate, its objects, the canonical fact and the first object's index.
struct WhyQuery {
  std::string pred, a, b, canonical;
  std::size_t k = 0;
};

[[noreturn]] inline void why_fail(const std::string& fact, const std::string& what) {
  throw InvalidArgument("--why " + detail::quote(fact) + ": " + what);
}

// The index of object @p n of @p r; InvalidArgument naming the objects if there is none.
HIFES_INLINE std::size_t why_object(const ObserveResult& r, const std::string& fact, const std::string& n)
#if HIFES_BODIES
{
  for (std::size_t k = 0; k < r.objects.size(); ++k) {
    if (r.objects[k] == n) return k;
  }
  std::string all;
  for (const auto& o : r.objects) all += (all.empty() ? "" : ", ") + o;
  why_fail(fact, "unknown object '" + n + "' (objects: " + all + ")");
}
#else
    ;
#endif

// Reads @p fact ("(on cup tray)", any case, "?" allowed after a usage). Unknown objects are
// reported later, by why_object(), after "was not learned".
HIFES_INLINE WhyQuery parse_why(const std::string& fact)
#if HIFES_BODIES
{
  WhyQuery q;
  std::string text = fact;
  for (auto& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (text.size() < 2 || text.front() != '(' || text.back() != ')')
    why_fail(fact, "expected a fact like (on cup tray)");
  std::istringstream in(text.substr(1, text.size() - 2));
  in >> q.pred >> q.a >> q.b;
  if (!q.pred.empty() && q.pred.back() == '?') q.pred.pop_back();
  const std::string& pred = q.pred;
  const bool usage = pred == "as-mat" || pred == "as-storage" || pred == "as-tray" || pred == "as-container";
  if (!(pred == "on" || pred == "in" || pred == "at" || usage) || q.a.empty() || (usage != q.b.empty())) {
    why_fail(fact,
             "expected (on|in OBJECT OTHER), (at OBJECT PLACE) or (as-mat|as-storage|as-tray|as-container "
             "OBJECT)");
  }
  q.canonical = "(" + pred + " " + q.a + (q.b.empty() ? "" : " " + q.b) + ")";
  return q;
}
#else
    ;
#endif

// Why object k (named a) is not at the place asked: where it ends, or its carrier.
HIFES_INLINE void why_not_at(std::ostream& out, const ObserveResult& r, std::size_t k, const std::string& a)
#if HIFES_BODIES
{
  const auto& st = r.state.states;
  const std::vector<std::string>& names = r.objects;
  const std::size_t last = st.frame_count() - 1;
  const Eigen::Vector3d p = r.state.estimate(k, last);
  for (const auto& g : r.task.goals) {
    if (g.object == k && g.kind != GoalKind::At) {
      out << "  " << a << " is " << (g.kind == GoalKind::On ? "on " : "in ") << names[*g.other]
          << " at the end: its place is its carrier's, stated through that relation\n";
      return;
    }
  }
  char buf[160];
  std::snprintf(buf, sizeof buf, "  %s ends at (%.3f, %.3f, %.3f) m (%s)", a.c_str(), p.x(), p.y(), p.z(),
                to_string(r.state.estimate_origin(k, last).kind));
  out << buf << ", which the goal's place regions put " << [&] {
    for (const auto& g : r.task.goals) {
      if (g.object == k && g.kind == GoalKind::At) return "in " + g.place;
    }
    return std::string("in no place");
  }() << "\n";
}
#else
    ;
#endif

// The relations of @p kind with carrier @p j (and object @p o when given), ended or not.
HIFES_INLINE std::vector<std::size_t> related(const ObserveResult& r, RelationKind kind,
                                              std::optional<std::size_t> o, std::size_t j)
#if HIFES_BODIES
{
  std::vector<std::size_t> out_rel;
  for (std::size_t i = 0; i < r.task.relations.size(); ++i) {
    const auto& rel = r.task.relations[i];
    if (rel.kind == kind && rel.carrier == j && (!o || rel.object == *o)) out_rel.push_back(i);
  }
  return out_rel;
}
#else
    ;
#endif

// A relation as a person reads it: the fact, its frames, and whether it was transient.
HIFES_INLINE std::string describe_relation(const ObserveResult& r, const Relation& rel)
#if HIFES_BODIES
{
  const std::vector<std::string>& names = r.objects;
  std::ostringstream d;
  d << "(" << (rel.kind == RelationKind::On ? "on " : "in ") << names[rel.object] << " " << names[rel.carrier]
    << ") from " << detail::at_frame(r, rel.start_frame);
  if (rel.end_frame) d << " to " << detail::at_frame(r, *rel.end_frame);
  if (rel.transient) d << ", transient (ended within gap_max: a missed detection, no usage)";
  return d.str();
}
#else
    ;
#endif

// Eq. 2 (put on) or Eq. 3 (@p into) at the stops of object @p o with @p j, the closest stop:
// each condition, met or not, and what it needed.
HIFES_INLINE std::string why_stop(const ObserveResult& r, std::size_t o, std::size_t j, bool into)
#if HIFES_BODIES
{
  const auto& st = r.state.states;
  const std::vector<std::string>& names = r.objects;
  std::ostringstream d;
  const auto& m = st.object(o).movement;
  const auto stops = stop_frames(m);
  if (stops.empty()) {
    d << "  " << names[o]
      << " never stops (Eq. 1: s_M never goes Yes -> No; K4 fills s_M across a gap in which nothing hides "
         "it)\n";
    return d.str();
  }
  const auto& p = st.pair(o, j);
  std::size_t best = stops.front();
  int best_score = -1;
  for (std::size_t n : stops) {
    const std::size_t at = r.state.ext.judged_frame ? judged_frame(st, p, n, r.state.params.gap_max) : n;
    const int score = (p.distance[at] == Distance::Near) +
                      (into ? p.hierarchy[at].is_one_way(j) : p.hierarchy[at].is_one_way(o)) * 2 +
                      (n >= 1 && p.co_movement[n - 1] != CoMovement::Yes);
    if (score > best_score) best = n, best_score = score;
  }
  const std::size_t n = best;
  const std::size_t at = r.state.ext.judged_frame ? judged_frame(st, p, n, r.state.params.gap_max) : n;
  d << "  closest: the stop of " << names[o] << " at " << detail::at_frame(r, n);
  if (at != n) d << ", judged at " << detail::at_frame(r, at);
  d << " (Eq. " << (into ? "3" : "2") << ")\n";
  const bool near = p.distance[at] == Distance::Near;
  d << "  " << (near ? "ok " : "NO ") << " S_D = " << detail::valued(p.distance, at)
    << (near ? "" : ", needs Near") << "\n";
  const std::size_t front = into ? j : o;
  const bool ow = p.hierarchy[at].is_one_way(front);
  d << "  " << (ow ? "ok " : "NO ") << " S_H = " << detail::valued(p.hierarchy, at, names)
    << (ow ? "" : ", needs One-way(" + names[front] + ")") << "\n";
  if (!ow && p.hierarchy[at].kind == HierarchyKind::Independent) {
    d << "      both were seen: no hiding; "
      << (into ? "a put-into that leaves the object visible needs partial occlusion (visible_fraction)"
               : "a put-on that leaves the lower object visible needs visible support")
      << (r.state.ext.visible_support ? "" : " (switched off)") << "\n";
  } else if (!ow && p.hierarchy[at].kind == HierarchyKind::Unknown) {
    d << "      K1 gives One-way when " << names[into ? o : j] << " vanishes right after being Near "
      << names[front] << "; K2 keeps it while both are missed\n";
  }
  const bool sc = n >= 1 && p.co_movement[n - 1] != CoMovement::Yes;
  d << "  " << (sc ? "ok " : "NO ")
    << " S_C at the frame before = " << (n >= 1 ? detail::valued(p.co_movement, n - 1) : std::string("-"))
    << (sc ? ", not Yes" : ", Yes: they were carried in together, not put") << "\n";
  if (!into && r.state.ext.visible_support) {
    const auto pk = detail::rest_position_from(r.state, o, n), pj = detail::rest_position_from(r.state, j, n);
    if (pk && pj) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "  visible support: %s rests %.3f m above %s and %.3f m from it sideways (needs >= "
                    "%.3f above, < %.3f sideways)\n",
                    names[o].c_str(), pk->z() - pj->z(), names[j].c_str(), (*pk - *pj).head<2>().norm(),
                    r.state.params.support_gap, 0.5 * r.state.params.d_near);
      d << buf;
    }
  }
  return d.str();
}
#else
    ;
#endif

// Why (on|in a b) was not learned: its relations that ended, or the stops that came closest.
HIFES_INLINE void why_not_relation(std::ostream& out, const ObserveResult& r, const WhyQuery& q,
                                   std::size_t j)
#if HIFES_BODIES
{
  const std::size_t k = q.k;
  const std::string &a = q.a, &b = q.b;
  const RelationKind kind = q.pred == "on" ? RelationKind::On : RelationKind::In;
  const auto rels = related(r, kind, k, j);
  for (std::size_t i : rels) {
    out << "  " << describe_relation(r, r.task.relations[i])
        << (r.task.relations[i].end_frame ? ": it ended, so it is no goal\n" : "\n");
  }
  if (rels.empty()) {
    out << "  no "
        << (kind == RelationKind::On ? "LOAD of " + a + " onto " + b : "BOX of " + a + " into " + b)
        << " was found\n";
    out << why_stop(r, k, j, kind == RelationKind::In);
    if (kind == RelationKind::In) {
      out << "  a cover (" << b << " put over " << a << ") needs a LOAD of " << b << " onto " << a
          << " resting within cover_rise of its previous rest, " << b << " the taller by cover_fit:\n"
          << why_stop(r, j, k, false);
    }
  }
}
#else
    ;
#endif

// Why a usage of object k was not learned: no relation to show it, or it was never moved.
HIFES_INLINE void why_not_usage(std::ostream& out, const ObserveResult& r, const WhyQuery& q)
#if HIFES_BODIES
{
  const auto& st = r.state.states;
  const std::vector<std::string>& names = r.objects;
  const std::size_t k = q.k;
  const std::string& pred = q.pred;
  const std::string& a = q.a;
  const bool mat = pred == "as-mat" || pred == "as-tray";
  const RelationKind kind = mat ? RelationKind::On : RelationKind::In;
  const auto rels = related(r, kind, std::nullopt, k);
  if (rels.empty()) {
    out << "  it needs " << (mat ? "an object put on " : "an object put into ") << a << ", and none was:\n";
    // the other object that came closest
    for (std::size_t o = 0; o < names.size(); ++o) {
      if (o == k || stop_frames(st.object(o).movement).empty()) continue;
      const auto& p = st.pair(o, k);
      bool ever_near = false;
      for (std::size_t n = 0; n < st.frame_count() && !ever_near; ++n)
        ever_near = p.distance[n] == Distance::Near;
      if (!ever_near) continue;
      out << "  " << names[o] << ":\n" << why_stop(r, o, k, !mat);
    }
    return;
  }
  for (std::size_t i : rels) {
    const auto& rel = r.task.relations[i];
    out << "  " << describe_relation(r, rel) << "\n";
    if (pred == "as-tray" || pred == "as-container") {
      // what learn_task() reads (add_usages())
      CarryEvidence carry;
      carry.scan(r.state, rel, rel.start_frame, rel.end_frame ? *rel.end_frame : st.frame_count());
      const double moved = carry.moved;
      const bool with = carry.carried.has_value();
      char buf[200];
      std::snprintf(
          buf, sizeof buf,
          "  while it held, %s moved %.3f m (needs > a_disp = %.3f) and %s with S_C = Yes (its load's, "
          "or that of what hides its load and moves with it)\n",
          a.c_str(), moved, r.state.params.a_disp, with ? "moved" : "never moved");
      out << buf;
    }
  }
}
#else
    ;
#endif
}  // namespace detail

/// @brief "Why not": for a goal or usage fact the user expected, "(on cup tray)", "(as-mat tray)"
/// (the paper's "as-mat?" spelling too), says whether it holds and, if not, which condition
/// failed and where: for on / in, the stops of the object at which Eq. 2 / Eq. 3 (or visible
/// support, or a cover) came closest, each condition with its value, the rule that filled it or
/// the rule that would have; for at, where the object ended; for a usage, the relation it needs.
/// @throws InvalidArgument on a malformed fact or an unknown object, with the fact quoted.
HIFES_INLINE std::string why_not(const ObserveResult& r, const std::string& fact)
#if HIFES_BODIES
{
  detail::WhyQuery q = detail::parse_why(fact);
  const auto goals = r.goal_strings();
  const auto usages = r.usage_strings();
  std::ostringstream out;
  if (std::find(goals.begin(), goals.end(), q.canonical) != goals.end() ||
      std::find(usages.begin(), usages.end(), q.canonical) != usages.end()) {
    out << q.canonical << " holds";
    return out.str() + " (see --explain for the evidence)\n";
  }
  out << q.canonical << " was not learned.\n";
  q.k = detail::why_object(r, fact, q.a);
  if (q.pred == "at")
    detail::why_not_at(out, r, q.k, q.a);
  else if (q.pred == "on" || q.pred == "in")
    detail::why_not_relation(out, r, q, detail::why_object(r, fact, q.b));
  else
    detail::why_not_usage(out, r, q);
  return out.str();
}
#else
    ;
#endif

}  // namespace hifes
