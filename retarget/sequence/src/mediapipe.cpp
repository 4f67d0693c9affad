// MediaPipe Face Landmarker blendshapes as JSON (trackers.h).
#include <algorithm>
#include <cmath>
#include <set>
#include <unordered_map>
#include <vector>

#include "json_cursor.h"
#include "sequence/error.h"
#include "sequence/livelinkface.h"
#include "sequence/trackers.h"
#include "text_input.h"

namespace retarget {

using detail::JsonCursor;
using detail::quote;

namespace {

constexpr char kNeutral[] = "_neutral";

struct Frames {
  std::vector<std::string> channels;  // from the first frame with blendshapes
  std::unordered_map<std::string, int> index;
  int channels_line = 0;                  // where that frame starts
  std::vector<std::vector<double>> rows;  // empty: no face in that frame
  std::vector<double> times;              // seconds or (key "timestamp") as written
  int with_time = 0, with_ms_key = 0;
  int first_line = 0;  // first frame's line, for "has a timestamp" messages
};

void read_frame(JsonCursor& json, Frames& f) {
  const int frame = static_cast<int>(f.rows.size());
  const std::string where = "frame " + std::to_string(frame);
  const int line = json.line(), column = json.column();
  if (frame == 0) f.first_line = line;
  json.begin_object(where);
  std::set<std::string> keys;
  bool has_time = false, has_shapes = false;
  double time = 0;
  std::vector<std::pair<std::string, double>> scores;
  std::vector<std::pair<int, int>> score_at;
  std::string key;
  while (json.next_key(key)) {
    if (!keys.insert(key).second) json.fail(where + ": key " + quote(key) + " appears twice");
    if (key == "timestamp" || key == "timestamp_ms" || key == "timestampMs") {
      if (has_time) json.fail(where + ": two timestamps (timestamp and timestamp_ms)");
      has_time = true;
      const int tl = json.line(), tc = json.column();
      time = json.number(where + " " + key);
      if (std::abs(time) > 1e13) json.fail_at(tl, tc, where + ": timestamp out of range");
      if (key != "timestamp") {
        time /= 1000.0;
        ++f.with_ms_key;
      }
      if (!f.times.empty() && time <= f.times.back()) {
        json.fail_at(tl, tc,
                     where + ": timestamp " + detail::format_double(time) +
                         " is not after the previous frame's " +
                         detail::format_double(f.times.back()) + ", expected increasing times");
      }
    } else if (key == "blendshapes") {
      has_shapes = true;
      json.begin_array(where + " blendshapes");
      while (json.next_item()) {
        const std::string item = where + " blendshapes[" + std::to_string(scores.size()) + "]";
        const int il = json.line(), ic = json.column();
        json.begin_object(item);
        std::string name;
        double score = 0;
        bool has_name = false, has_score = false;
        std::string k;
        while (json.next_key(k)) {
          if (k == "categoryName" && !has_name) {
            name = json.string(item + " categoryName");
            has_name = true;
          } else if (k == "score" && !has_score) {
            score = json.number(item + " score");
            has_score = true;
          } else if (k == "categoryName" || k == "score") {
            json.fail(item + ": key " + quote(k) + " appears twice");
          } else {
            json.skip_value();
          }
        }
        if (!has_name || !has_score) {
          json.fail_at(il, ic, item + ": expected {\"categoryName\": ..., \"score\": ...}");
        }
        if (name.empty()) json.fail_at(il, ic, item + ": empty categoryName");
        if (name == kNeutral) continue;
        scores.emplace_back(std::move(name), score);
        score_at.emplace_back(il, ic);
      }
    } else {
      json.skip_value();
    }
  }
  if (!has_shapes) {
    json.fail_at(line, column,
                 where +
                     ": no \"blendshapes\" list, expected {\"timestamp\": ..., "
                     "\"blendshapes\": [{\"categoryName\": ..., \"score\": ...}, ...]}");
  }
  if (frame > 0 && has_time != (f.with_time > 0)) {
    json.fail_at(line, column,
                 where +
                     (has_time ? " has a timestamp but frame 0 (line "
                               : " has no timestamp but frame 0 (line ") +
                     std::to_string(f.first_line) + (has_time ? ") has none" : ") has one") +
                     ", expected every frame alike");
  }
  if (has_time) {
    f.times.push_back(time);
    ++f.with_time;
  }
  std::vector<double> row;
  if (!scores.empty()) {
    if (f.channels.empty()) {
      if (scores.size() > detail::kMaxChannels) {
        json.fail_at(line, column, where + ": more categories than a sequence may hold");
      }
      for (size_t i = 0; i < scores.size(); ++i) {
        if (!f.index.emplace(scores[i].first, static_cast<int>(i)).second) {
          json.fail_at(score_at[i].first, score_at[i].second,
                       where + ": category " + quote(scores[i].first) + " appears twice");
        }
        f.channels.push_back(scores[i].first);
      }
      f.channels_line = line;
    }
    row.assign(f.channels.size(), 0.0);
    std::vector<uint8_t> seen(f.channels.size(), 0);
    for (size_t i = 0; i < scores.size(); ++i) {
      const auto it = f.index.find(scores[i].first);
      if (it == f.index.end()) {
        json.fail_at(score_at[i].first, score_at[i].second,
                     where + ": category " + quote(scores[i].first) +
                         " is not one of the first frame's (line " +
                         std::to_string(f.channels_line) + "), expected the same categories");
      }
      if (seen[it->second]) {
        json.fail_at(score_at[i].first, score_at[i].second,
                     where + ": category " + quote(scores[i].first) + " appears twice");
      }
      seen[it->second] = 1;
      row[it->second] = scores[i].second;
    }
    for (size_t j = 0; j < seen.size(); ++j) {
      if (!seen[j]) {
        json.fail_at(line, column,
                     where + ": category " + quote(f.channels[j]) + " is missing (frame on line " +
                         std::to_string(f.channels_line) +
                         " has it), expected the same categories");
      }
    }
  }
  f.rows.push_back(std::move(row));
}

}  // namespace

Sequence parse_mediapipe(const std::string& text, const std::string& file,
                         const ReadOptions& options) {
  JsonCursor json(text, file);
  Frames f;
  const char first = json.peek();
  if (first == '[') {
    json.begin_array("the file");
    while (json.next_item()) read_frame(json, f);
    if (!json.at_end()) json.fail("text after the closing ']', expected the end of the file");
  } else if (first == '{') {
    while (!json.at_end()) read_frame(json, f);  // one object a line (JSON Lines)
  } else if (first == 0) {
    throw InputError(file, 0, 0, "file is empty, expected MediaPipe blendshape frames");
  } else {
    json.fail("expected a JSON array of frames or one frame object a line");
  }
  if (f.rows.empty()) throw InputError(file, 1, 1, "no frames, expected at least one");
  if (f.channels.empty()) {
    throw InputError(file, 1, 1, "no frame has blendshapes (no face found in any frame)");
  }

  Sequence seq;
  seq.format = "mediapipe";
  seq.channels = f.channels;
  const int n = static_cast<int>(f.rows.size()), c = static_cast<int>(f.channels.size());
  seq.values = Eigen::MatrixXd::Zero(n, c);
  seq.valid.assign(n, 0);
  for (int r = 0; r < n; ++r) {
    if (f.rows[r].empty()) continue;
    seq.valid[r] = 1;
    for (int j = 0; j < c; ++j) seq.values(r, j) = f.rows[r][j];
  }
  if (f.with_time > 0) {
    if (f.with_ms_key == 0 && n > 1) {
      std::vector<double> d;
      for (int r = 1; r < n; ++r) d.push_back(f.times[r] - f.times[r - 1]);
      std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
      if (d[d.size() / 2] > 1.0) {
        for (double& t : f.times) t /= 1000.0;
        seq.notes.push_back("timestamps read as milliseconds (median spacing above 1)");
      }
    }
    const int64_t gaps = assign_frames_from_times(seq, f.times, options.fps, "timestamps");
    seq.notes.push_back("frame indices from timestamps: " + std::to_string(gaps) +
                        " skipped frame(s) left as gaps");
  } else {
    seq.fps = options.fps > 0 ? options.fps : 30.0;
    seq.frames.resize(n);
    for (int r = 0; r < n; ++r) seq.frames[r] = r;
    seq.notes.push_back("no timestamps: frames 0, 1, 2, ... at " + detail::format_double(seq.fps) +
                        " fps" + (options.fps > 0 ? "" : " (assumed; --fps)"));
  }
  const int lost = n - seq.num_valid();
  if (lost > 0) {
    seq.notes.push_back(std::to_string(lost) +
                        " frame(s) without blendshapes (no face) kept as invalid frames");
  }
  return seq;
}

}  // namespace retarget
