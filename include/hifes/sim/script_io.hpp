// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The demonstration script file format (docs/simulation.md): a line per setting, object,
/// place or action, read with errors that name the line and the column.

#include <hifes/detail/extern_template.hpp>
#include <hifes/detail/text.hpp>
#include <hifes/errors.hpp>
#include <hifes/input.hpp>
#include <hifes/sim/demonstration.hpp>
#include <hifes/track/names.hpp>

#include <fstream>
#include <istream>
#include <string>
#include <vector>

namespace hifes::sim {

namespace detail {
#if HIFES_BODIES
// The script reader: one line at a time, each fault at its line and column.
class ScriptReader {
 public:
  ScriptReader(std::istream& in, std::string source) : in_(in), source_(std::move(source)) {}

  Script read() {
    std::string line;
    for (LineStatus st; (st = read_line(in_, line, input_limits::script.max_line)) != LineStatus::End;) {
      ++no_;
      if (st == LineStatus::TooLong) {
        ::hifes::detail::fail_limit(source_, no_, input_limits::script.max_line + 1,
                                    "expected a line of at most " +
                                        std::to_string(input_limits::script.max_line) +
                                        " bytes, found a longer one");
      }
      if (!header_) {
        if (line != "# hifes-script 1")
          fail(1, "expected '# hifes-script 1' as the first line, found " + ::hifes::detail::quote(line));
        header_ = true;
        continue;
      }
      const std::string body = line.substr(0, line.find('#'));
      w_ = ::hifes::detail::split_words(body);
      if (w_.empty()) continue;
      kw_ = std::string(w_[0].text);
      end_col_ = body.size() + 1;
      statement();
    }
    return finish();
  }

 private:
  [[noreturn]] void fail(std::size_t col, const std::string& what) const {
    ::hifes::detail::fail_parse(source_, no_, col, what);
  }
  double num(std::size_t i) const {
    if (i >= w_.size()) fail(end_col_, "expected a number, found end of line");
    const auto d = ::hifes::detail::parse_decimal(w_[i].text);
    if (!d)
      fail(w_[i].column, "expected a finite decimal number, found " + ::hifes::detail::quote(w_[i].text));
    return *d;
  }
  std::string name(std::size_t i) const {
    if (i >= w_.size()) fail(end_col_, "expected a name, found end of line");
    if (!is_valid_name(w_[i].text))
      fail(w_[i].column, "expected a name (a letter, then letters, digits, '-' or '_'), found " +
                             ::hifes::detail::quote(w_[i].text));
    return to_lower_name(w_[i].text);
  }
  void arity(std::size_t n) const {
    if (w_.size() > n)
      fail(w_[n].column, "expected end of line, found " + ::hifes::detail::quote(w_[n].text));
    if (w_.size() < n)
      fail(end_col_, "expected " + std::to_string(n - 1) + " values after '" + kw_ + "', found " +
                         std::to_string(w_.size() - 1));
  }
  Eigen::Vector3d vec(std::size_t i) const { return Eigen::Vector3d(num(i), num(i + 1), num(i + 2)); }
  // A setting's value in its range (setting_fault), checked where it is written.
  void setting(double& into) const {
    arity(2);
    into = num(1);
    if (const auto fault = setting_fault(kw_, into)) fail(w_[1].column, *fault);
  }

  // One statement: a setting, the view, a place, an object, an action or a frame-out.
  void statement() {
    const auto& w = w_;
    const std::string& kw = kw_;
    const std::size_t no = no_;
    auto& tm = s_.tracker;
    auto& s = s_;
    if (kw == "duration") {
      setting(s.duration);
      size_line_ = no;
    } else if (kw == "rate") {
      setting(tm.rate_hz);
      size_line_ = no;
    } else if (kw == "jitter")
      setting(tm.time_jitter);
    else if (kw == "frame-drop")
      setting(tm.frame_drop);
    else if (kw == "noise")
      setting(tm.position_sigma);
    else if (kw == "dropout")
      setting(tm.dropout);
    else if (kw == "visible-fraction") {
      arity(2);
      const double v = num(1);
      if (v != 0.0 && v != 1.0)
        fail(w[1].column, "expected 0 or 1, found " + ::hifes::detail::quote(w[1].text));
      tm.visible_fraction = v == 1.0;
    } else if (kw == "view") {
      arity(7);
      tm.view_min = vec(1);
      tm.view_max = vec(4);
    } else if (kw == "place") {
      arity(8);
      s.places.push_back({name(1), vec(2), vec(5)});
      if ((s.places.back().min.array() > s.places.back().max.array()).any())
        fail(w[5].column, "expected max >= min on each axis");
    } else if (kw == "object") {
      object_line();
    } else if (kw == "move" || kw == "lift-off") {
      arity(7);
      s.actions.push_back(
          {kw == "move" ? ActionKind::Move : ActionKind::LiftOff, name(3), "", vec(4), num(1), num(2), 0.15});
    } else if (kw == "put-on" && w.size() == 6) {
      s.actions.push_back({ActionKind::PutOn, name(3), name(4), {}, num(1), num(2), 0.15, num(5)});
      if (!(s.actions.back().sink >= 0.0)) fail(w[5].column, "expected a sink >= 0 (m)");
    } else if (kw == "put-on" || kw == "put-into" || kw == "cover") {
      arity(5);
      const ActionKind k = kw == "put-on"     ? ActionKind::PutOn
                           : kw == "put-into" ? ActionKind::PutInto
                                              : ActionKind::Cover;
      s.actions.push_back({k, name(3), name(4), {}, num(1), num(2), 0.15});
    } else if (kw == "frame-out") {
      arity(3);
      tm.frame_outs.emplace_back(num(1), num(2));
      frame_out_lines_.push_back(no);
    } else {
      fail(w[0].column,
           "expected duration, rate, jitter, frame-drop, noise, dropout, visible-fraction, view, place, "
           "object, move, lift-off, put-on, put-into, cover or frame-out, found " +
               ::hifes::detail::quote(kw));
    }
    if (kw == "move" || kw == "lift-off" || kw == "put-on" || kw == "put-into" || kw == "cover") {
      action_lines_.push_back(no);
      const auto& a = s.actions.back();
      if (!(a.start >= 0.0 && a.duration > 0.0))
        fail(w[1].column, "expected a start >= 0 and a duration > 0");
    }
  }

  void object_line() {
    const auto& w = w_;
    const std::size_t no = no_;
    arity(8);
    SimObject o;
    o.name = name(1);
    const std::string shape(w[2].text);
    if (shape == "dish")
      o.shape = Shape::Dish;
    else if (shape == "box")
      o.shape = Shape::Box;
    else if (shape == "toy")
      o.shape = Shape::Toy;
    else if (shape == "cup")
      o.shape = Shape::Cup;
    else
      fail(w[2].column, "expected a shape dish, box, toy or cup, found " + ::hifes::detail::quote(shape));
    o.radius = num(3);
    o.height = num(4);
    if (!(o.radius > 0.0 && o.height > 0.0)) fail(w[3].column, "expected a positive radius and height");
    o.position = vec(5);
    o.line = no;
    s_.objects.push_back(o);
    object_lines_.push_back(no);
  }

  // What only the whole script shows, at the line of the object, action or frame-out concerned.
  Script finish() {
    if (!header_) {
      no_ = 1;
      fail(1, "expected '# hifes-script 1', found an empty file");
    }
    if (s_.objects.empty()) fail(1, "expected at least one 'object' line, found none");
    if (const auto fault = detail::script_fault(s_)) {
      using In = detail::ScriptFault::In;
      no_ = (fault->in == In::Object   ? object_lines_
             : fault->in == In::Action ? action_lines_
                                       : frame_out_lines_)[fault->index];
      fail(1, fault->what);
    }
    if (const auto fault = size_fault(s_)) ::hifes::detail::fail_limit(source_, size_line_, 1, *fault);
    return s_;
  }

  std::istream& in_;
  std::string source_;
  Script s_;
  std::size_t no_ = 0;
  bool header_ = false;
  std::vector<::hifes::detail::Field> w_;                                   // the line's words
  std::string kw_;                                                          // its first
  std::size_t end_col_ = 1;                                                 // the column after its last
  std::vector<std::size_t> object_lines_, action_lines_, frame_out_lines_;  // for script_fault()
  std::size_t size_line_ = 1;  // the later of the duration and rate lines, for size_fault()
};
#endif
}  // namespace detail

/// @brief Reads a script. @throws ParseError naming source:line:column (a setting out of its
/// range at its value; what only the whole script shows, detail::script_fault(), at the line of
/// the object, action or frame-out concerned); LimitError beyond GeneratorLimits at the later
/// of the duration and rate lines.
///
/// ```
/// # hifes-script 1
/// duration 10
/// rate 15                # Hz; also: jitter F, frame-drop P, noise SIGMA_M, dropout P
/// view XMIN YMIN ZMIN XMAX YMAX ZMAX
/// place NAME XMIN YMIN ZMIN XMAX YMAX ZMAX
/// object NAME dish|box|toy|cup RADIUS HEIGHT X Y Z
/// move START DURATION OBJECT X Y Z
/// put-on START DURATION OBJECT TARGET [SINK]   # SINK m: nests into TARGET (dishes of one kind)
/// put-into START DURATION OBJECT TARGET
/// cover START DURATION CONTAINER OBJECT   # the container turned over the object
/// lift-off START DURATION CONTAINER X Y Z # a turned-over container lifted off, to X Y Z
/// frame-out FROM TO
/// visible-fraction 0|1   # report how much of each object is seen (a track-format extension)
/// ```
HIFES_INLINE Script read_script(std::istream& in, const std::string& source = "<stream>")
#if HIFES_BODIES
{
  return detail::ScriptReader(in, source).read();
}
#else
    ;
#endif

/// @brief Reads the script file at @p path. @throws ParseError, or InvalidArgument if unreadable.
HIFES_INLINE Script read_script_file(const std::string& path)
#if HIFES_BODIES
{
  std::ifstream in = open_input(path, input_limits::script);
  return read_script(in, path);
}
#else
    ;
#endif

}  // namespace hifes::sim
