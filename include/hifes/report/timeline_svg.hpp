// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Timelines like the paper's Fig. 5 as a plain SVG: per object recognizability and
/// movement, per pair distance, co-movement and visual hierarchy over time; values filled by a
/// rule are lighter, hatched and labelled with the rule; events are marked; goals and usages are
/// written beneath. No drawing library is needed.

#include <hifes/detail/extern_template.hpp>
#include <hifes/detail/text.hpp>
#include <hifes/infer/observe.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace hifes {

/// @brief Options of write_timeline_svg().
struct TimelineOptions {
  double width = 1100;  ///< px, whole picture
  /// Pairs shown: all when there are at most this many objects, else only pairs that interact
  /// (Near, One-way or co-moving at some frame).
  std::size_t all_pairs_up_to = 3;
  std::string title;  ///< the title at the top (empty: none)
};

namespace detail {

HIFES_INLINE std::string xml_escape(const std::string& s)
#if HIFES_BODIES
{
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}
#else
    ;
#endif

HIFES_INLINE std::string fmt(double v)
#if HIFES_BODIES
{
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}
#else
    ;
#endif

struct Cell {
  std::string colour;
  std::string label;  // the value's name, for the tooltip and the legend
  Source source;
};

// A row of the picture: its label and one cell per frame.
struct Row {
  std::string label;
  std::vector<Cell> cells;
};

// The picture's geometry: where a time and a frame fall, and the rows' sizes.
struct TimelineLayout {
  const StateSet& st;
  double width;
  double t0, t1;
  double left = 250, right = 20, row_h = 18, gap = 4, top = 60;
  double rows_h = 0;  // the height of all rows

  TimelineLayout(const StateSet& s, double w, std::size_t rows)
      : st(s),
        width(w),
        t0(s.time(0)),
        t1(s.frame_count() > 1 ? s.time(s.frame_count() - 1) : s.time(0) + 1.0),
        rows_h(static_cast<double>(rows) * (row_h + gap)) {}
  double plot_w() const { return width - left - right; }
  double x_of(double t) const { return left + plot_w() * (t - t0) / (t1 - t0); }
  // Frame n covers [mid(n-1,n), mid(n,n+1)].
  double x_lo(std::size_t n) const { return n == 0 ? x_of(t0) : x_of(0.5 * (st.time(n - 1) + st.time(n))); }
  double x_hi(std::size_t n) const {
    return n + 1 >= st.frame_count() ? x_of(t1) : x_of(0.5 * (st.time(n) + st.time(n + 1)));
  }
};

HIFES_INLINE std::string object_colour(std::size_t k)
#if HIFES_BODIES
{
  static const char* palette[] = {"#2e7d32", "#ef6c00", "#1565c0", "#8e24aa",
                                  "#c62828", "#00838f", "#6d4c41", "#558b2f"};
  return palette[k % 8];
}
#else
    ;
#endif

inline double text_width(const std::string& t) { return 7.2 * static_cast<double>(t.size()); }

// The rows: per object recognizability and movement; per pair shown, distance, co-movement and
// hierarchy.
HIFES_INLINE std::vector<Row> timeline_rows(const ObserveResult& r, const TimelineOptions& opt)
#if HIFES_BODIES
{
  const auto& st = r.state.states;
  const std::size_t nf = st.frame_count(), no = st.object_count();
  const auto obj_colour = object_colour;
  std::vector<Row> rows;
  for (std::size_t k = 0; k < no; ++k) {
    Row rec{r.objects[k] + "  Recog.", {}}, mov{r.objects[k] + "  Move.", {}};
    for (std::size_t n = 0; n < nf; ++n) {
      const bool seen = st.object(k).recognizability[n] == Recognizability::Rec;
      rec.cells.push_back({seen ? "#66bb6a" : "#bdbdbd", seen ? "Rec" : "Unrec", Source::Observed});
      const auto m = st.object(k).movement[n];
      mov.cells.push_back({m == Movement::Yes  ? "#fb8c00"
                           : m == Movement::No ? "#42a5f5"
                                               : "#ffffff",
                           to_string(m), st.object(k).movement.source(n)});
    }
    rows.push_back(rec);
    rows.push_back(mov);
  }
  for (std::size_t i = 0; i < st.pair_count(); ++i) {
    const PairView p = st.pair_at(i);  // stored or derived
    bool interacts = no <= opt.all_pairs_up_to;
    for (std::size_t n = 0; n < nf && !interacts; ++n) {
      interacts = p.distance[n] == Distance::Near || p.hierarchy[n].is_one_way() ||
                  p.co_movement[n] == CoMovement::Yes;
    }
    if (!interacts) continue;
    const std::string name = r.objects[p.pair.first] + " ~ " + r.objects[p.pair.second];
    Row d{name + "  Distance", {}}, c{name + "  Co-move.", {}}, h{name + "  Hierarchy", {}};
    for (std::size_t n = 0; n < nf; ++n) {
      const auto dv = p.distance[n];
      d.cells.push_back({dv == Distance::Near  ? "#7e57c2"
                         : dv == Distance::Far ? "#d1c4e9"
                                               : "#ffffff",
                         to_string(dv), p.distance.source(n)});
      const auto cv = p.co_movement[n];
      c.cells.push_back({cv == CoMovement::Yes  ? "#26a69a"
                         : cv == CoMovement::No ? "#f48fb1"
                                                : "#ffffff",
                         to_string(cv), p.co_movement.source(n)});
      const auto hv = p.hierarchy[n];
      std::string colour = "#ffffff", label = to_string(hv.kind);
      if (hv.kind == HierarchyKind::Independent) colour = "#e0e0e0";
      if (hv.kind == HierarchyKind::Mutual) colour = "#fdd835";
      if (hv.is_one_way()) colour = obj_colour(hv.front), label = "One-way(" + r.objects[hv.front] + ")";
      h.cells.push_back({colour, label, p.hierarchy.source(n)});
    }
    rows.push_back(d);
    rows.push_back(c);
    rows.push_back(h);
  }
  return rows;
}
#else
    ;
#endif

// An event's label under the rows: right of its line (left of it near the right edge), on the
// first text line where it does not overlap an earlier label.
struct Label {
  double x;
  bool anchor_end;
  std::size_t level;
  std::string text;
};

// The labels of the LOAD and BOX events, and the number of text lines they take.
HIFES_INLINE std::vector<Label> event_labels(const ObserveResult& r, const TimelineLayout& g,
                                             std::size_t* levels)
#if HIFES_BODIES
{
  const auto text_w = text_width;
  const auto x_of = [&](double t) { return g.x_of(t); };
  std::vector<Label> labels;
  std::vector<double> level_end;  // right edge of the last label on each text line
  for (const auto& e : r.events) {
    if (e.type != EventType::Load && e.type != EventType::Box) continue;
    Label l{x_of(e.time), false, 0,
            std::string(e.type == EventType::Load ? "LOAD " : "BOX ") + r.objects[e.object] + " → " +
                r.objects[*e.other]};
    double lo = l.x + 3, hi = l.x + 3 + text_w(l.text);
    if (hi > g.width - 10) l.anchor_end = true, hi = l.x - 3, lo = hi - text_w(l.text);
    while (l.level < level_end.size() && level_end[l.level] > lo) ++l.level;
    if (l.level == level_end.size()) level_end.push_back(0);
    level_end[l.level] = hi + 8;
    labels.push_back(std::move(l));
  }
  *levels = level_end.size();
  return labels;
}
#else
    ;
#endif

// The legend, from @p legend_y down; @p end_y is set to its last line's y.
HIFES_INLINE std::string timeline_legend(const ObserveResult& r, double width, double legend_y, double* end_y)
#if HIFES_BODIES
{
  const auto text_w = text_width;
  const auto obj_colour = object_colour;
  const std::size_t no = r.objects.size();
  std::ostringstream legend;
  double lx = 10, ly = legend_y;
  const auto place = [&](double w) {
    if (lx > 10 && lx + w > width - 10) lx = 10, ly += 24;
    const double x = lx;
    lx += w + 14;
    return x;
  };
  const auto swatch = [&](const std::string& colour, const std::string& text) {
    const double x = place(18 + text_w(text));
    legend << "<rect x=\"" << fmt(x) << "\" y=\"" << fmt(ly) << "\" width=\"14\" height=\"14\" fill=\""
           << colour << "\" stroke=\"#9e9e9e\" stroke-width=\"0.5\"/><text x=\"" << fmt(x + 18) << "\" y=\""
           << fmt(ly + 12) << "\">" << xml_escape(text) << "</text>\n";
  };
  for (const auto& k :
       std::initializer_list<std::pair<const char*, const char*>>{{"#66bb6a", "Rec"},
                                                                  {"#bdbdbd", "Unrec"},
                                                                  {"#fb8c00", "moves: Yes"},
                                                                  {"#42a5f5", "moves: No"},
                                                                  {"#7e57c2", "Near"},
                                                                  {"#d1c4e9", "Far"},
                                                                  {"#26a69a", "co-moves: Yes"},
                                                                  {"#f48fb1", "co-moves: No"},
                                                                  {"#e0e0e0", "Independent"},
                                                                  {"#fdd835", "Mutual"},
                                                                  {"#ffffff", "Unknown"}}) {
    swatch(k.first, k.second);
  }
  lx = 10, ly += 24;
  for (std::size_t k = 0; k < no; ++k) swatch(obj_colour(k), "One-way(" + r.objects[k] + ")");
  {
    const std::string t = "filled by a rule (K1..K6, labelled)";
    const double x = place(18 + text_w(t));
    legend << "<rect x=\"" << fmt(x) << "\" y=\"" << fmt(ly)
           << "\" width=\"14\" height=\"14\" fill=\"#7e57c2\" fill-opacity=\"0.55\"/>"
           << "<rect x=\"" << fmt(x) << "\" y=\"" << fmt(ly)
           << "\" width=\"14\" height=\"14\" fill=\"url(#filled)\"/><text x=\"" << fmt(x + 18) << "\" y=\""
           << fmt(ly + 12) << "\">" << t << "</text>\n";
  }
  {
    const double x = place(6 + text_w("load / box"));
    legend << "<line x1=\"" << fmt(x) << "\" y1=\"" << fmt(ly) << "\" x2=\"" << fmt(x) << "\" y2=\""
           << fmt(ly + 14) << "\" stroke=\"#d50000\" stroke-width=\"2\"/><text x=\"" << fmt(x + 6)
           << "\" y=\"" << fmt(ly + 12) << "\">load / box</text>\n";
  }
  {
    const double x = place(6 + text_w("start / stop"));
    legend << "<line x1=\"" << fmt(x) << "\" y1=\"" << fmt(ly) << "\" x2=\"" << fmt(x) << "\" y2=\""
           << fmt(ly + 14) << "\" stroke=\"#616161\" stroke-dasharray=\"3,3\"/><text x=\"" << fmt(x + 6)
           << "\" y=\"" << fmt(ly + 12) << "\">start / stop</text>\n";
  }
  if (!r.gate.dropped.empty()) {
    const double x = place(18 + text_w("detection dropped by the gate"));
    legend << "<path d=\"M" << fmt(x + 3) << ' ' << fmt(ly + 3) << " L" << fmt(x + 11) << ' ' << fmt(ly + 3)
           << " L" << fmt(x + 7) << ' ' << fmt(ly + 11) << " Z\" fill=\"#d50000\"/><text x=\"" << fmt(x + 18)
           << "\" y=\"" << fmt(ly + 12) << "\">detection dropped by the gate</text>\n";
  }
  *end_y = ly;
  return legend.str();
}
#else
    ;
#endif

// The time axis: its ticks and their times.
HIFES_INLINE void write_time_axis(std::ostream& out, const TimelineLayout& g)
#if HIFES_BODIES
{
  const double t0 = g.t0, t1 = g.t1, top = g.top, rows_h = g.rows_h, left = g.left;
  const auto x_of = [&](double t) { return g.x_of(t); };
  // Ticks every 0.5, 1 or 5 s up to a minute, then 1, 2, 5 or 10 times a power of ten (at most 40
  // ticks whatever the span, 1e12 s too), counted by index so that a step below the times'
  // resolution cannot stall.
  const double span = t1 - t0;
  double step = span > 20 ? 5 : span > 8 ? 1 : 0.5;
  if (span > 60) {
    const double unit = std::pow(10.0, std::floor(std::log10(span / 10)));
    step = span / unit > 50 ? 10 * unit : span / unit > 20 ? 5 * unit : span / unit > 10 ? 2 * unit : unit;
  }
  out << "<g class=\"axis\">\n";
  const double k0 = std::ceil(t0 / step);
  for (int k = 0; k <= 40 && (k0 + k) * step <= t1 + 1e-9 * std::max(1.0, std::abs(t1)); ++k) {
    const double t = (k0 + k) * step;
    out << "<line x1=\"" << fmt(x_of(t)) << "\" y1=\"" << fmt(top - 6) << "\" x2=\"" << fmt(x_of(t))
        << "\" y2=\"" << fmt(top + rows_h) << "\" stroke=\"#eeeeee\"/><text x=\"" << fmt(x_of(t)) << "\" y=\""
        << fmt(top - 10) << "\" text-anchor=\"middle\">" << detail::format_number(t) << "</text>\n";
  }
  out << "<text x=\"" << fmt(left - 8) << "\" y=\"" << fmt(top - 10)
      << "\" text-anchor=\"end\">time [s]</text>\n</g>\n";
}
#else
    ;
#endif

// The rows: runs of equal value and source, hatched and labelled where a rule filled them.
HIFES_INLINE void write_rows(std::ostream& out, const TimelineLayout& g, const std::vector<Row>& rows)
#if HIFES_BODIES
{
  const auto& st = g.st;
  const double top = g.top, row_h = g.row_h, gap = g.gap, left = g.left, plot_w = g.plot_w();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double y = top + static_cast<double>(i) * (row_h + gap);
    out << "<g class=\"row\"><text x=\"" << fmt(left - 8) << "\" y=\"" << fmt(y + row_h - 5)
        << "\" text-anchor=\"end\">" << xml_escape(rows[i].label) << "</text>\n";
    const auto& cells = rows[i].cells;
    for (std::size_t a = 0; a < cells.size();) {
      std::size_t b = a;
      while (b < cells.size() && cells[b].colour == cells[a].colour && cells[b].source == cells[a].source &&
             cells[b].label == cells[a].label)
        ++b;
      const double xa = g.x_lo(a), xb = g.x_hi(b - 1);
      const bool filled = cells[a].source != Source::Observed && cells[a].label != "Unknown";
      out << "<rect x=\"" << fmt(xa) << "\" y=\"" << fmt(y) << "\" width=\"" << fmt(std::max(0.5, xb - xa))
          << "\" height=\"" << fmt(row_h) << "\" fill=\"" << cells[a].colour << "\""
          << (filled ? " fill-opacity=\"0.55\"" : "") << "><title>"
          << xml_escape(cells[a].label + (filled ? std::string(" (") + to_string(cells[a].source) + ")" : ""))
          << ", " << detail::format_rounded(st.time(a), 2) << "-" << detail::format_rounded(st.time(b - 1), 2)
          << " s</title></rect>\n";
      if (filled) {
        out << "<rect x=\"" << fmt(xa) << "\" y=\"" << fmt(y) << "\" width=\"" << fmt(std::max(0.5, xb - xa))
            << "\" height=\"" << fmt(row_h) << "\" fill=\"url(#filled)\"/>\n";
        if (xb - xa >= 20) {
          out << "<text class=\"rule\" x=\"" << fmt(0.5 * (xa + xb)) << "\" y=\"" << fmt(y + row_h - 5)
              << "\" text-anchor=\"middle\" font-size=\"10\" font-weight=\"bold\">"
              << to_string(cells[a].source) << "</text>\n";
        }
      }
      a = b;
    }
    out << "<rect x=\"" << fmt(left) << "\" y=\"" << fmt(y) << "\" width=\"" << fmt(plot_w) << "\" height=\""
        << fmt(row_h) << "\" fill=\"none\" stroke=\"#9e9e9e\" stroke-width=\"0.5\"/></g>\n";
  }
}
#else
    ;
#endif

// The gate's dropped detections, the events' lines and their labels.
HIFES_INLINE void write_events(std::ostream& out, const ObserveResult& r, const TimelineLayout& g,
                               const std::vector<Label>& labels)
#if HIFES_BODIES
{
  const double top = g.top, row_h = g.row_h, gap = g.gap, rows_h = g.rows_h;
  const auto x_of = [&](double t) { return g.x_of(t); };
  // Detections the gate dropped: a red tick on the object's recognizability row.
  if (!r.gate.dropped.empty()) {
    out << "<g class=\"dropped\">\n";
    for (const auto& d : r.gate.dropped) {
      const double x = x_of(d.time), y = top + static_cast<double>(2 * d.object) * (row_h + gap);
      out << "<path d=\"M" << fmt(x - 4) << ' ' << fmt(y) << " L" << fmt(x + 4) << ' ' << fmt(y) << " L"
          << fmt(x) << ' ' << fmt(y + 8) << " Z\" fill=\"#d50000\"><title>"
          << xml_escape("dropped by the gate (" + std::string(to_string(d.rule)) + ") at " +
                        detail::format_rounded(d.time, 2) + " s")
          << "</title></path>\n";
    }
    out << "</g>\n";
  }
  // Events.
  out << "<g class=\"events\">\n";
  for (const auto& e : r.events) {
    const double x = x_of(e.time);
    const bool rel = e.type == EventType::Load || e.type == EventType::Box;
    const std::string text = std::string(to_string(e.type)) + " " + r.objects[e.object] +
                             (e.other ? " → " + r.objects[*e.other] : "");
    out << "<line x1=\"" << fmt(x) << "\" y1=\"" << fmt(top - 4) << "\" x2=\"" << fmt(x) << "\" y2=\""
        << fmt(top + rows_h) << "\" stroke=\"" << (rel ? "#d50000" : "#616161") << "\" stroke-width=\""
        << (rel ? "2" : "0.8") << "\"" << (rel ? "" : " stroke-dasharray=\"3,3\"") << "><title>"
        << xml_escape(text + " at " + detail::format_rounded(e.time, 2) + " s") << "</title></line>\n";
  }
  for (const auto& l : labels) {
    out << "<text x=\"" << fmt(l.anchor_end ? l.x - 3 : l.x + 3) << "\" y=\""
        << fmt(top + rows_h + 14 + 16.0 * static_cast<double>(l.level)) << "\""
        << (l.anchor_end ? " text-anchor=\"end\"" : "") << " fill=\"#d50000\" font-weight=\"bold\">"
        << xml_escape(l.text) << "</text>\n";
  }
  out << "</g>\n";
}
#else
    ;
#endif

// The goals, usages and warnings beneath the picture, from @p text_y.
HIFES_INLINE void write_result(std::ostream& out, const ObserveResult& r, double text_y,
                               const std::vector<std::string>& goals, const std::vector<std::string>& usages)
#if HIFES_BODIES
{
  // Goals and usages.
  out << "<g class=\"result\"><text x=\"10\" y=\"" << fmt(text_y)
      << "\" font-weight=\"bold\">Task goal</text>\n";
  double y = text_y;
  for (const auto& g : goals)
    out << "<text x=\"24\" y=\"" << fmt(y += 20) << "\">" << xml_escape(g) << "</text>\n";
  out << "<text x=\"10\" y=\"" << fmt(y += 24) << "\" font-weight=\"bold\">Object usages</text>\n";
  if (usages.empty()) out << "<text x=\"24\" y=\"" << fmt(y += 20) << "\">(none)</text>\n";
  for (const auto& u : usages)
    out << "<text x=\"24\" y=\"" << fmt(y += 20) << "\">" << xml_escape(u) << "</text>\n";
  if (!r.warnings.empty()) {
    out << "<text x=\"10\" y=\"" << fmt(y += 24)
        << "\" font-weight=\"bold\" fill=\"#c62828\">Warnings</text>\n";
    for (const auto& w : r.warnings) {
      out << "<text x=\"24\" y=\"" << fmt(y += 20) << "\" fill=\"#c62828\">"
          << xml_escape(std::string(to_string(w.code)) + ": " + w.message) << "</text>\n";
    }
  }
}
#else
    ;
#endif

}  // namespace detail

/// @brief Writes the timeline of @p r as SVG to @p out.
HIFES_INLINE void write_timeline_svg(std::ostream& out, const ObserveResult& r,
                                     const TimelineOptions& opt = {})
#if HIFES_BODIES
{
  using detail::fmt;
  using detail::xml_escape;
  const auto rows = detail::timeline_rows(r, opt);
  const detail::TimelineLayout g(r.state.states, opt.width, rows.size());
  const auto goals = r.goal_strings();
  const auto usages = r.usage_strings(true);
  std::size_t levels = 0;
  const auto labels = detail::event_labels(r, g, &levels);
  double ly = 0;
  const std::string legend =
      detail::timeline_legend(r, opt.width, g.top + g.rows_h + 26 + 16.0 * static_cast<double>(levels), &ly);
  const double text_y = ly + 46;
  const double height =
      text_y + 20.0 * static_cast<double>(1 + goals.size() + std::max<std::size_t>(1, usages.size())) + 24 +
      (r.warnings.empty() ? 0.0 : 24.0 + 20.0 * static_cast<double>(r.warnings.size()));

  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << fmt(opt.width) << "\" height=\""
      << fmt(height) << "\" viewBox=\"0 0 " << fmt(opt.width) << ' ' << fmt(height)
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<defs><pattern id=\"filled\" width=\"6\" height=\"6\" patternUnits=\"userSpaceOnUse\" "
         "patternTransform=\"rotate(45)\">"
      << "<rect width=\"6\" height=\"6\" fill=\"#ffffff\" fill-opacity=\"0.45\"/><line x1=\"0\" y1=\"0\" "
         "x2=\"0\" y2=\"6\" stroke=\"#000000\" "
         "stroke-opacity=\"0.35\" stroke-width=\"1.5\"/></pattern></defs>\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  out << "<text x=\"10\" y=\"22\" font-size=\"15\" font-weight=\"bold\">"
      << xml_escape(opt.title.empty() ? "Hi-Fes state variables" : opt.title) << "</text>\n";
  detail::write_time_axis(out, g);
  detail::write_rows(out, g, rows);
  detail::write_events(out, r, g, labels);
  out << "<g class=\"legend\">\n" << legend << "</g>\n";
  detail::write_result(out, r, text_y, goals, usages);
  out << "</g>\n</svg>\n";
}
#else
    ;
#endif

}  // namespace hifes
