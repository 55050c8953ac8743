// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Reader and writer of the track file format, version 1 (docs/track-format.md).

#include <hifes/detail/extern_template.hpp>
#include <hifes/detail/text.hpp>
#include <hifes/errors.hpp>
#include <hifes/infer/parameters.hpp>
#include <hifes/input.hpp>
#include <hifes/track/names.hpp>
#include <hifes/track/sequence.hpp>

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <istream>
#include <limits>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

namespace hifes {

/// @brief Limits of the reader; a line longer than this is refused, not buffered.
inline constexpr std::size_t max_track_line_bytes = input_limits::track.max_line;

/// @brief How read_track() reads.
struct TrackReadOptions {
  /// Refuse the track, with LimitError at the first row of the frame that goes beyond, once it
  /// holds more pairs or objects x frames than the inference takes (check_inference_size()): a
  /// track too large to observe ends there instead of being read whole first. (How many pairs
  /// the inference stores is known only once it reads the positions: check_stored_pairs().)
  bool within_inference_limits = false;
  /// Count the frames against SequenceLimits::max_observations (frames x objects) and, with
  /// within_inference_limits, the inference's objects x frames. False only for
  /// read_track_frames() handing each frame on to a consumer that holds some of them (an
  /// Observer releasing its history: `hifes observe --follow`), which refuses what it holds
  /// beyond those limits itself.
  bool count_frames = true;
};

namespace detail {

template <typename Scalar>
class TrackReader {
 public:
  TrackReader(std::istream& in, std::string source, const TrackReadOptions& options = {})
      : in_(in), source_(std::move(source)), options_(options) {}

  TrackSequence<Scalar> read() {
    read_first_line();
    read_directives_and_header();
    read_rows();
    return std::move(seq_);
  }

  /// A frame as read_track_frames() hands it on: the header (no frames), its time, one
  /// observation per object.
  using OnFrame =
      std::function<void(const TrackSequence<Scalar>&, Scalar, const std::vector<Observation<Scalar>>&)>;
  /// Reads line by line, handing on each frame as soon as it is complete instead of keeping it.
  TrackSequence<Scalar> read_frames(OnFrame on_frame) {
    on_frame_ = std::move(on_frame);
    return read();
  }

 private:
  [[noreturn]] void fail(std::size_t column, const std::string& what) const {
    fail_parse(source_, line_no_, column, what);
  }
  [[noreturn]] void fail_at_limit(std::size_t column, const std::string& what) const {
    fail_limit(source_, line_no_, column, what);
  }

  // Reads the next line into line_; false at end of input. Strips a trailing CR. The stream is
  // read in blocks of buffer_bytes (its own buffer may be small, as std::cin's is).
  bool next_line() {
    line_.clear();
    bool any = false;
    for (;;) {
      if (pos_ == end_ && !refill()) break;
      any = true;
      const char* b = buf_.data() + pos_;
      const char* nl = static_cast<const char*>(std::memchr(b, '\n', end_ - pos_));
      const std::size_t take = nl != nullptr ? static_cast<std::size_t>(nl - b) : end_ - pos_;
      if (line_.size() + take > max_track_line_bytes) {
        ++line_no_;
        fail_at_limit(max_track_line_bytes + 1, "expected a line of at most " +
                                                    std::to_string(max_track_line_bytes) +
                                                    " bytes, found a longer one");
      }
      line_.append(b, take);
      pos_ += take;
      if (nl != nullptr) {
        ++pos_;
        break;
      }
    }
    if (!any) return false;
    ++line_no_;
    last_line_bytes_ = line_.size() + 1;
    consumed_ += last_line_bytes_;
    if (!line_.empty() && line_.back() == '\r') line_.pop_back();
    return true;
  }

  bool refill() {
    if (at_end_) return false;
    if (buf_.empty()) buf_.resize(buffer_bytes);
    std::streamsize got = 0;
    if (on_frame_) {
      // A live stream (a tracker's pipe): what has arrived, up to the end of a line, never a
      // block that would wait for more lines. What the stream has buffered has arrived (taken
      // whole: std::cin without sync_with_stdio(false) buffers nothing, so it goes character by
      // character); past it, one character at a time until a line ends.
      auto* sb = in_.rdbuf();
      while (static_cast<std::size_t>(got) < buf_.size()) {
        const std::streamsize room = static_cast<std::streamsize>(buf_.size()) - got;
        const std::streamsize ready = std::min(sb->in_avail(), room);
        if (ready > 0) {
          char* at = buf_.data() + got;
          const std::streamsize n = sb->sgetn(at, ready);
          got += n;
          if (n <= 0 || std::memchr(at, '\n', static_cast<std::size_t>(n)) != nullptr) break;
          continue;
        }
        const auto c = sb->sbumpc();
        if (c == std::char_traits<char>::eof()) break;
        buf_[static_cast<std::size_t>(got++)] = std::char_traits<char>::to_char_type(c);
        if (c == '\n') break;
      }
    } else {
      got = in_.rdbuf()->sgetn(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    }
    pos_ = 0;
    end_ = got > 0 ? static_cast<std::size_t>(got) : 0;
    if (end_ == 0) {
      at_end_ = true;
      in_.setstate(std::ios::eofbit);
    }
    return end_ != 0;
  }

  static bool blank(std::string_view s) { return trim(s).empty(); }

  void read_first_line() {
    if (!next_line()) {
      line_no_ = 1;
      fail(1, "expected '# hifes-track 1', found an empty file");
    }
    if (line_ != "# hifes-track 1") {
      if (line_.rfind("# hifes-track", 0) == 0) {
        fail(15, "expected format version 1 ('# hifes-track 1'), found " + quote(line_));
      }
      fail(1, "expected '# hifes-track 1' as the first line, found " + quote(line_));
    }
  }

  void read_directives_and_header() {
    for (;;) {
      if (!next_line()) fail(1, "expected the header row 'time,object,recognized,x,y,z', found end of file");
      if (blank(line_)) continue;
      if (line_[0] == '#') {
        directive();
        continue;
      }
      header();
      header_bytes_ = consumed_;
      return;
    }
  }

  void directive() {
    // "# KEYWORD ..." with a known keyword is a directive; any other '#' line is a comment.
    if (line_.size() < 2 || line_[1] != ' ') return;
    const auto words = split_words(std::string_view(line_).substr(2), 3);
    if (words.empty()) return;
    const std::string_view kw = words[0].text;
    const std::size_t end_col = line_.size() + 1;
    if (kw == "frame") {
      if (words.size() != 2)
        fail(words.size() < 2 ? end_col : words[2].column, "expected '# frame NAME', found " + quote(line_));
      if (!is_valid_name(words[1].text))
        fail(words[1].column, "expected a frame name, found " + quote(words[1].text));
      seq_.set_frame_name(std::string(words[1].text));
    } else if (kw == "place") {
      if (words.size() < 2)
        fail(end_col, "expected '# place NAME xmin ymin zmin xmax ymax zmax', found end of line");
      if (!is_valid_name(words[1].text))
        fail(words[1].column, "expected a place name, found " + quote(words[1].text));
      if (words.size() < 8)
        fail(end_col, "expected 6 numbers after the place name, found " + std::to_string(words.size() - 2));
      if (words.size() > 8)
        fail(words[8].column, "expected end of line after 6 numbers, found " + quote(words[8].text));
      double v[6];
      for (int i = 0; i < 6; ++i) {
        const auto& w = words[static_cast<std::size_t>(i) + 2];
        const auto d = parse_decimal(w.text);
        if (!d) fail(w.column, "expected a finite decimal number, found " + quote(w.text));
        v[i] = *d;
      }
      for (int i = 0; i < 3; ++i) {
        if (v[i] > v[i + 3])
          fail(words[static_cast<std::size_t>(i) + 5].column, "expected max >= min on each axis, found " +
                                                                  format_number(v[i + 3]) + " < " +
                                                                  format_number(v[i]));
      }
      const std::string name = to_lower_name(words[1].text);
      for (const auto& p : seq_.places()) {
        if (p.name == name) fail(words[1].column, "expected a new place name, found '" + name + "' again");
      }
      place_lines_.emplace_back(name, line_no_);
      seq_.add_place(
          name, Eigen::Matrix<Scalar, 3, 1>(cast(v[0], words[2]), cast(v[1], words[3]), cast(v[2], words[4])),
          Eigen::Matrix<Scalar, 3, 1>(cast(v[3], words[5]), cast(v[4], words[6]), cast(v[5], words[7])));
    } else if (kw == "param") {
      if (words.size() < 3) fail(end_col, "expected '# param NAME VALUE', found " + quote(line_));
      if (words.size() > 3)
        fail(words[3].column, "expected end of line after the value, found " + quote(words[3].text));
      if (!is_valid_name(words[1].text))
        fail(words[1].column, "expected a parameter name, found " + quote(words[1].text));
      const auto d = parse_decimal(words[2].text);
      if (!d) fail(words[2].column, "expected a finite decimal number, found " + quote(words[2].text));
      // Checked here, so that an unknown name or an absurd value is reported where it is.
      Parameters check;
      const std::string pname(words[1].text);
      const bool known = check.find(pname) != nullptr;
      try {
        check.set(pname, *d);
      } catch (const InvalidArgument& e) {
        fail(known ? words[2].column : words[1].column, e.message());
      }
      const auto seen = param_lines_.find(pname);
      if (seen != param_lines_.end()) {
        fail(words[1].column, "expected each parameter once, found '" + pname + "' again (first at line " +
                                  std::to_string(seen->second) + ")");
      }
      param_lines_[pname] = line_no_;
      seq_.set_param(pname, *d);
    }
  }

  Scalar cast(double v, const Field& f) const {
    if (std::abs(v) > static_cast<double>(std::numeric_limits<Scalar>::max())) {
      fail(f.column, "expected a number within the range of the scalar type, found " + quote(f.text));
    }
    return static_cast<Scalar>(v);
  }

  void header() {
    const auto fields = split_fields(line_);
    col_count_ = fields.size();
    // the known columns; the first six are required
    const std::pair<const char*, std::size_t*> known[] = {
        {"time", &c_time_}, {"object", &c_object_}, {"recognized", &c_rec_},      {"x", &c_x_},
        {"y", &c_y_},       {"z", &c_z_},           {"visible_fraction", &c_vis_}};
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const auto& f = fields[i];
      if (f.text.empty()) fail(f.column, "expected a column name, found an empty one");
      for (std::size_t j = 0; j < i; ++j) {
        if (fields[j].text == f.text)
          fail(f.column, "expected distinct column names, found " + quote(f.text) + " twice");
      }
      for (const auto& [name, column] : known) {
        if (f.text == name) *column = i;
      }
    }
    for (std::size_t i = 0; i < 6; ++i) {
      if (*known[i].second == npos) {
        fail(1, std::string("expected a header with the column '") + known[i].first +
                    "' (required: time,object,recognized,x,y,z), found " + quote(line_));
      }
    }
  }

  void read_rows() {
    bool any_row = false;
    while (next_line()) {
      if (blank(line_)) continue;
      if (line_[0] == '#') fail(1, "expected a data row, found a '#' line after the header");
      any_row = true;
      row();
    }
    if (!any_row) {
      ++line_no_;
      fail(1, "expected at least one data row after the header, found end of file");
    }
    ++line_no_;
    close_frame(1);
  }

  void row() {
    split_fields_into(line_, fields_);
    const auto& fields = fields_;
    if (fields.size() != col_count_) {
      const std::size_t col = fields.size() < col_count_ ? line_.size() + 1 : fields[col_count_].column;
      fail(col, "expected " + std::to_string(col_count_) + " fields (as the header), found " +
                    std::to_string(fields.size()));
    }
    frame_of_row(fields[c_time_]);
    const std::size_t index = object_of_row(fields[c_object_]);
    current_[index] = observation_of_row(fields);
    seen_[index] = 1;
    // Read live, a frame is handed on as soon as every object has its row (not when the next
    // frame begins); the first frame ends with the next one's first row, which says it was all.
    if (on_frame_ && !in_first_ && row_in_frame_ == seq_.object_count()) close_frame(line_.size() + 1);
  }

  // The row's time: the current frame's, or it closes that frame and opens the next.
  void frame_of_row(const Field& ft) {
    Scalar time = frame_time_;
    if (!have_frame_ || ft.text != time_text_) {  // the rows of a frame repeat its time's text
      const auto t = parse_decimal(ft.text);
      if (!t)
        fail(ft.column, "expected a time in seconds (a finite decimal number), found " + quote(ft.text));
      time = cast(*t, ft);
    }
    if (!have_frame_ && frames_read() > 0 && time <= frame_time_) {  // read live: the last frame is closed
      if (time < frame_time_) {
        fail(ft.column, "expected a time >= " + format_number(frame_time_) +
                            " (frames in increasing time), found " + quote(ft.text) + ": time goes back");
      }
      fail(ft.column, "expected a time > " + format_number(frame_time_) + ", found " + quote(ft.text) +
                          ": the frame at that time already has a row for every object");
    }
    if (have_frame_) {
      if (time < frame_time_) {
        fail(ft.column, "expected a time >= " + format_number(frame_time_) +
                            " (frames in increasing time), found " + quote(ft.text) + ": time goes back");
      }
      if (time > frame_time_) {
        closed_by_row_ = true;
        close_frame(ft.column);
      }
    }
    if (!have_frame_) {
      have_frame_ = true;
      frame_time_ = time;
      time_text_.assign(ft.text);
      frame_line_ = line_no_;
      row_in_frame_ = 0;
      if (!in_first_) seen_.assign(seq_.object_count(), 0);  // the first frame defines the objects
    }
  }

  // The index of the row's object: new in the first frame, else an object of the first frame
  // not yet in this one.
  std::size_t object_of_row(const Field& fo) {
    // The name of an object of the first frame, in that frame's order, is valid: no check.
    const bool in_order =
        !in_first_ && row_in_frame_ < first_names_.size() && same_name(first_names_[row_in_frame_], fo.text);
    if (!in_order && !is_valid_name(fo.text)) {
      fail(fo.column,
           "expected an object name (a letter, then letters, digits, '-' or '_'), found " + quote(fo.text));
    }
    std::size_t index = 0;
    if (in_order) {
      index = row_in_frame_;  // rows in the first frame's order: no lookup
      if (seen_[index])
        fail(fo.column, "expected each object once per frame, found '" + first_names_[index] +
                            "' twice in the frame at time " + format_number(frame_time_));
    } else if (in_first_) {
      const std::string name = to_lower_name(fo.text);
      for (std::size_t i = 0; i < first_names_.size(); ++i) {
        if (first_names_[i] == name)
          fail(fo.column, "expected each object once per frame, found '" + name +
                              "' twice in the frame at time " + format_number(frame_time_));
      }
      for (const auto& [place, line] : place_lines_) {
        if (place == name) {
          fail(fo.column, "expected an object name that no place has, found '" + name +
                              "', the place of line " + std::to_string(line) +
                              " (the plan could not tell them apart)");
        }
      }
      if (first_names_.size() >= SequenceLimits::max_objects) {
        fail_at_limit(fo.column, "expected at most " + std::to_string(SequenceLimits::max_objects) +
                                     " objects, found more");
      }
      index = first_names_.size();
      first_names_.push_back(name);
      current_.emplace_back();
      seen_.push_back(0);
    } else {
      const std::string name = to_lower_name(fo.text);
      const auto found = index_of_.find(name);
      if (found == index_of_.end())
        fail(fo.column, "expected an object of the first frame, found unknown object '" + name + "'");
      index = found->second;
      if (seen_[index])
        fail(fo.column, "expected each object once per frame, found '" + name +
                            "' twice in the frame at time " + format_number(frame_time_));
    }
    ++row_in_frame_;
    return index;
  }

  // The row's observation: recognized, and then its position (and visible fraction).
  Observation<Scalar> observation_of_row(const std::vector<Field>& fields) const {
    const Field& fr = fields[c_rec_];
    if (fr.text != "0" && fr.text != "1")
      fail(fr.column, "expected recognized 0 or 1, found " + quote(fr.text));
    Observation<Scalar> o;
    o.recognized = fr.text == "1";
    if (o.recognized) {
      const std::size_t pc[3] = {c_x_, c_y_, c_z_};
      for (int a = 0; a < 3; ++a) {
        const Field& f = fields[pc[a]];
        if (f.text.empty())
          fail(f.column,
               std::string("expected coordinate ") + "xyz"[a] + " (recognized is 1), found an empty field");
        const auto d = parse_decimal(f.text);
        if (!d)
          fail(f.column, std::string("expected coordinate ") + "xyz"[a] +
                             " as a finite decimal number in metres, found " + quote(f.text));
        o.position[a] = cast(*d, f);
      }
      if (c_vis_ != npos && !fields[c_vis_].text.empty()) {
        const Field& f = fields[c_vis_];
        const auto d = parse_decimal(f.text);
        if (!d || *d < 0.0 || *d > 1.0)
          fail(f.column, "expected visible_fraction in [0, 1], found " + quote(f.text));
        o.visible_fraction = static_cast<Scalar>(*d);
      }
    }
    return o;
  }

  void close_frame(std::size_t column) {
    if (!have_frame_) return;
    if (in_first_) {
      seq_ = rebuild_with_objects(first_names_);
      in_first_ = false;
      for (std::size_t k = 0; k < first_names_.size(); ++k) index_of_.emplace(first_names_[k], k);
      reserve_from_size_hint();
    }
    for (std::size_t k = 0; k < seq_.object_count(); ++k) {
      if (!seen_[k]) {
        fail(column, "expected a row for object '" + seq_.object_names()[k] + "' in the frame at time " +
                         format_number(frame_time_) + " (from line " + std::to_string(frame_line_) +
                         "), found none");
      }
    }
    if (options_.count_frames &&
        (frames_read() + 1) * seq_.object_count() > SequenceLimits::max_observations) {
      fail_at_limit(column, "expected at most " + std::to_string(SequenceLimits::max_observations) +
                                " observations (frames x objects), found more");
    }
    if (options_.within_inference_limits)
      check_inference_size(seq_.object_count(), options_.count_frames ? frames_read() + 1 : 1, source_,
                           frame_line_);
    if (on_frame_) {
      on_frame_(seq_, frame_time_, current_);
      ++frames_;
    } else {
      seq_.append_frame(frame_time_, current_);
    }
    have_frame_ = false;
  }

  // With the stream's size known (a file), room for the frames its first frame's bytes suggest,
  // so that the sequence is not copied while it grows (which needs twice the memory at the end).
  std::size_t frames_read() const noexcept { return on_frame_ ? frames_ : seq_.frame_count(); }

  void reserve_from_size_hint() {
    // the line that closed the first frame is the second frame's
    const std::size_t first_end = consumed_ - (closed_by_row_ ? last_line_bytes_ : 0);
    if (size_hint_ <= first_end || first_end <= header_bytes_) return;
    const double frame_bytes = static_cast<double>(first_end - header_bytes_);
    const double frames = static_cast<double>(size_hint_ - header_bytes_) / frame_bytes * 1.1 + 16.0;
    const std::size_t n = seq_.object_count();
    if (n == 0 || frames > static_cast<double>(SequenceLimits::max_observations / n)) return;
    seq_.reserve_frames(static_cast<std::size_t>(frames));
  }

  // True when @p name (lower case) equals @p text case-insensitively.
  static bool same_name(const std::string& name, std::string_view text) noexcept {
    if (name.size() != text.size()) return false;
    for (std::size_t i = 0; i < text.size(); ++i) {
      char c = text[i];
      if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
      if (c != name[i]) return false;
    }
    return true;
  }

  // The sequence's places/params/frame were read before the object names were known.
  TrackSequence<Scalar> rebuild_with_objects(const std::vector<std::string>& names) const {
    TrackSequence<Scalar> s(names);
    for (const auto& p : seq_.places()) s.add_place(p.name, p.min, p.max);
    for (const auto& [k, v] : seq_.params()) s.set_param(k, v);
    s.set_frame_name(seq_.frame_name());
    return s;
  }

  static constexpr std::size_t npos = static_cast<std::size_t>(-1);
  std::istream& in_;
  std::string source_;
  TrackReadOptions options_;
  std::string line_;
  std::size_t line_no_ = 0;
  std::size_t col_count_ = 0;
  std::size_t c_time_ = npos, c_object_ = npos, c_rec_ = npos, c_x_ = npos, c_y_ = npos, c_z_ = npos,
              c_vis_ = npos;
  TrackSequence<Scalar> seq_;
  bool in_first_ = true;
  bool have_frame_ = false;
  Scalar frame_time_ = 0;
  std::size_t frame_line_ = 0;
  std::vector<std::string> first_names_;
  std::vector<std::pair<std::string, std::size_t>> place_lines_;  // each place and its line
  std::map<std::string, std::size_t> param_lines_;                // each parameter and its line
  std::vector<Observation<Scalar>> current_;                      // the frame being read, by object
  std::vector<std::uint8_t> seen_;                                // ... and which objects it has
  std::vector<Field> fields_;                                     // row()'s, reused
  std::unordered_map<std::string, std::size_t> index_of_;         // object name -> index
  std::string time_text_;                                         // the current frame's time as written
  std::size_t row_in_frame_ = 0;
  static constexpr std::size_t buffer_bytes = std::size_t{1} << 16;
  std::vector<char> buf_;
  OnFrame on_frame_;        // read_frames(): where each frame goes
  std::size_t frames_ = 0;  // ... and how many went
  std::size_t pos_ = 0, end_ = 0;
  bool at_end_ = false;
  std::size_t consumed_ = 0;  // bytes of the lines read so far
  std::size_t last_line_bytes_ = 0;
  bool closed_by_row_ = false;    // close_frame was called by a row of the next frame
  std::size_t header_bytes_ = 0;  // ... up to and including the header row

 public:
  std::size_t size_hint_ = 0;  // the stream's size in bytes, when known (read_track_file)
};

}  // namespace detail

/// @brief Reads a track file (format version 1) from @p in.
/// @param in the stream to read
/// @param source the name used in error messages (a file name, or "<stdin>").
/// @param options what else to refuse while reading (TrackReadOptions).
/// @throws ParseError naming source:line:column, what was expected and what was found;
/// LimitError (a ParseError) beyond a documented limit.
template <typename Scalar = double>
[[nodiscard]] TrackSequence<Scalar> read_track(std::istream& in, const std::string& source = "<stream>",
                                               const TrackReadOptions& options = {}) {
  return detail::TrackReader<Scalar>(in, source, options).read();
}

/// @brief Reads a track from @p in as it arrives (a tracker's pipe), calling
/// `on_frame(header, time, observations)` for each frame as soon as it is complete: once every
/// object has its row (the first frame, which names the objects: at the next frame's first
/// row). The frames are not kept. The same format, checks and errors as read_track(), plus: a
/// row at the time of a frame already complete is an error at that row.
/// @return the header: objects, places, parameters and frame name, no frames.
/// @throws ParseError / LimitError as read_track(), and whatever @p on_frame throws.
template <typename Scalar = double, typename OnFrame>
TrackSequence<Scalar> read_track_frames(std::istream& in, const std::string& source, OnFrame&& on_frame,
                                        const TrackReadOptions& options = {}) {
  return detail::TrackReader<Scalar>(in, source, options).read_frames(std::forward<OnFrame>(on_frame));
}

/// @brief Reads the track file at @p path. @throws ParseError, or InvalidArgument when it is
/// missing, not a regular file (a directory, a device); LimitError over input_limits::track.
template <typename Scalar = double>
[[nodiscard]] TrackSequence<Scalar> read_track_file(const std::string& path,
                                                    const TrackReadOptions& options = {}) {
  std::ifstream in = open_input(path, input_limits::track);
  detail::TrackReader<Scalar> reader(in, path, options);
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec) reader.size_hint_ = static_cast<std::size_t>(size);
  return reader.read();
}

/// @brief Writes @p seq in track format version 1; read_track gives back an equal sequence.
///
/// The column visible_fraction (an extension, docs/track-format.md) is written only when some
/// observation has one. Numbers are written in their shortest round-trip form.
template <typename Scalar>
void write_track(std::ostream& out, const TrackSequence<Scalar>& seq) {
  using detail::format_number;
  out << "# hifes-track 1\n";
  if (!seq.frame_name().empty()) out << "# frame " << seq.frame_name() << "\n";
  for (const auto& p : seq.places()) {
    out << "# place " << p.name;
    for (int i = 0; i < 3; ++i) out << ' ' << format_number(p.min[i]);
    for (int i = 0; i < 3; ++i) out << ' ' << format_number(p.max[i]);
    out << "\n";
  }
  for (const auto& [k, v] : seq.params()) out << "# param " << k << ' ' << format_number(v) << "\n";
  const bool vis = seq.has_visible_fraction();
  out << (vis ? "time,object,recognized,x,y,z,visible_fraction\n" : "time,object,recognized,x,y,z\n");
  std::string line;
  for (const auto frame : seq) {
    const std::string t = format_number(frame.time());
    for (std::size_t k = 0; k < frame.size(); ++k) {
      const auto& o = frame[k];
      line = t;
      line += ',';
      line += seq.object_names()[k];
      if (o.recognized) {
        line += ",1,";
        line += format_number(o.position.x());
        line += ',';
        line += format_number(o.position.y());
        line += ',';
        line += format_number(o.position.z());
        if (vis) {
          line += ',';
          if (o.visible_fraction) line += format_number(*o.visible_fraction);
        }
      } else {
        line += vis ? ",0,,,," : ",0,,,";
      }
      line += '\n';
      out << line;
    }
  }
}

/// @brief Writes @p seq to the file at @p path. @throws InvalidArgument if it cannot be written.
template <typename Scalar>
void write_track_file(const std::string& path, const TrackSequence<Scalar>& seq) {
  std::ofstream out(path, std::ios::binary);
  if (!out) detail::fail_input(path + ": cannot open for writing");
  write_track(out, seq);
  out.close();
  if (out.fail()) detail::fail_input(path + ": cannot write (the disk is full or the file was removed)");
}

// The compiled mode (detail/extern_template.hpp).
HIFES_EXTERN_TEMPLATE(TrackSequence<double> read_track<double>(std::istream&, const std::string&,
                                                               const TrackReadOptions&))
HIFES_EXTERN_TEMPLATE(TrackSequence<double> read_track_file<double>(const std::string&,
                                                                    const TrackReadOptions&))

}  // namespace hifes
