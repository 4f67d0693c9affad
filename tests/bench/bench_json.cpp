// JSON tracker formats: the sequence library's pull reader (json_cursor, behind
// retarget::parse_audio2face and parse_mediapipe) against nlohmann-json's SAX interface
// (nlohmann::json::sax_parse) and its DOM (nlohmann::json::parse) on the same text, in this
// process. Prints MB/s of each and its time over the reader's.
//
// The SAX handler collects every string and number and nothing else: no checks, no messages,
// the floor of a SAX-based reader; "json_cursor, collecting only" is the same floor for the
// pull reader (the readers' own figures include their checks and the key paths of messages). "SAX +
// positions" also counts the bytes the lexer consumes (an iterator that counts), which a reader
// needs to name the line and column of what it refuses (a short weightMat row, a duplicate
// name): nlohmann's SAX events carry no position.
//
//   bench_json [frames]   (default 20000: about 10 MB of Audio2Face, 30 MB of MediaPipe)
// Figures only: nothing here asserts a time.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "../../retarget/sequence/src/json_cursor.h"  // private to the sequence library
#include "sequence/channel_names.h"
#include "sequence/trackers.h"

namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

// An Audio2Face export of `frames` x the 52 ARKit names, weights with up to 6 decimals.
std::string audio2face_text(int frames) {
  const std::vector<std::string>& names = retarget::arkit_blendshape_names();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> weight(0.0, 1.0);
  std::string s = "{\n    \"exportFps\": 60,\n    \"trackPath\": \"/World/audio2face/Player\",\n";
  s += "    \"numPoses\": " + std::to_string(names.size()) + ",\n";
  s += "    \"numFrames\": " + std::to_string(frames) + ",\n    \"facsNames\": [\n";
  for (size_t i = 0; i < names.size(); ++i)
    s += "        \"" + names[i] + "\"" + (i + 1 < names.size() ? ",\n" : "\n");
  s += "    ],\n    \"weightMat\": [\n";
  char number[32];
  for (int f = 0; f < frames; ++f) {
    s += "        [";
    for (size_t i = 0; i < names.size(); ++i) {
      std::snprintf(number, sizeof number, "%.6g", weight(rng));
      s += number;
      if (i + 1 < names.size()) s += ", ";
    }
    s += f + 1 < frames ? "],\n" : "]\n";
  }
  s += "    ]\n}\n";
  return s;
}

// A MediaPipe Face Landmarker dump: an array of frames, each with its 52 named scores.
std::string mediapipe_text(int frames) {
  const std::vector<std::string>& names = retarget::arkit_blendshape_names();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> score(0.0, 1.0);
  std::string s = "[\n";
  char number[32];
  for (int f = 0; f < frames; ++f) {
    std::snprintf(number, sizeof number, "%.3f", f * 1000.0 / 30.0);
    s += std::string("{\"timestamp\": ") + number + ", \"blendshapes\": [";
    for (size_t i = 0; i < names.size(); ++i) {
      std::snprintf(number, sizeof number, "%.6g", score(rng));
      s += "{\"index\": " + std::to_string(i) + ", \"categoryName\": \"" + names[i] +
           "\", \"score\": " + number + "}" + (i + 1 < names.size() ? ", " : "");
    }
    s += f + 1 < frames ? "]},\n" : "]}\n";
  }
  s += "]\n";
  return s;
}

// Collects strings (names) and numbers (weights, scores) with the depth of each, as a reader of
// either format would keep them.
struct Collector : nlohmann::json_sax<json> {
  std::vector<std::string> strings;
  std::vector<double> numbers;
  std::vector<size_t> row_widths;  // numbers per innermost array
  size_t width = 0;
  int depth = 0;
  const size_t* consumed = nullptr;  // bytes the lexer took, when counted
  std::vector<size_t> array_starts;  // where each array began (with positions)

  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t v) override { return number(static_cast<double>(v)); }
  bool number_unsigned(number_unsigned_t v) override { return number(static_cast<double>(v)); }
  bool number_float(number_float_t v, const string_t&) override { return number(v); }
  bool string(string_t& v) override {
    strings.push_back(v);
    return true;
  }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { return ++depth, true; }
  bool key(string_t&) override { return true; }
  bool end_object() override { return --depth, true; }
  bool start_array(std::size_t) override {
    ++depth;
    width = 0;
    if (consumed) array_starts.push_back(*consumed - 1);
    return true;
  }
  bool end_array() override {
    --depth;
    row_widths.push_back(width);
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    return false;
  }
  bool number(double v) {
    numbers.push_back(v);
    ++width;
    return true;
  }
};

// The pull reader doing what Collector does: every string and number, walked generically.
void pull_collect(retarget::detail::JsonCursor& json, std::vector<std::string>& strings,
                  std::vector<double>& numbers) {
  switch (json.peek()) {
    case '{': {
      json.begin_object("value");
      std::string key;
      while (json.next_key(key)) pull_collect(json, strings, numbers);
      return;
    }
    case '[':
      json.begin_array("value");
      while (json.next_item()) pull_collect(json, strings, numbers);
      return;
    case '"':
      strings.push_back(json.string("value"));
      return;
    case '0':
      numbers.push_back(json.number("value"));
      return;
    default:
      json.skip_value();
  }
}

// A char iterator that counts how far it has been advanced (the lexer's position).
struct CountingIterator {
  using iterator_category = std::forward_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;
  const char* at;
  size_t* consumed;
  reference operator*() const { return *at; }
  CountingIterator& operator++() {
    ++at;
    ++*consumed;
    return *this;
  }
  CountingIterator operator++(int) {
    CountingIterator before = *this;
    ++*this;
    return before;
  }
  bool operator==(const CountingIterator& o) const { return at == o.at; }
  bool operator!=(const CountingIterator& o) const { return at != o.at; }
};

// The best of `repeats` runs of `work`, in seconds.
double best_of(int repeats, const std::function<void()>& work) {
  double best = 1e30;
  for (int r = 0; r < repeats; ++r) {
    const auto start = Clock::now();
    work();
    best = std::min(best, std::chrono::duration<double>(Clock::now() - start).count());
  }
  return best;
}

void compare(const char* format, const std::string& text,
             const std::function<size_t(const std::string&)>& reader) {
  const int repeats = 5;
  const double mb = static_cast<double>(text.size()) / 1e6;
  size_t kept = 0;
  const double cursor = best_of(repeats, [&] { kept = reader(text); });
  size_t pull_numbers = 0, sax_numbers = 0, counted_numbers = 0, dom_size = 0;
  const double pull = best_of(repeats, [&] {
    retarget::detail::JsonCursor json(text, "bench.json");
    std::vector<std::string> strings;
    std::vector<double> numbers;
    pull_collect(json, strings, numbers);
    pull_numbers = numbers.size();
  });
  const double sax = best_of(repeats, [&] {
    Collector c;
    if (!json::sax_parse(text, &c)) std::abort();
    sax_numbers = c.numbers.size();
  });
  const double counted = best_of(repeats, [&] {
    Collector c;
    size_t consumed = 0;
    c.consumed = &consumed;
    const CountingIterator first{text.data(), &consumed};
    const CountingIterator last{text.data() + text.size(), &consumed};
    if (!json::sax_parse(first, last, &c)) std::abort();
    counted_numbers = c.numbers.size();
  });
  const double dom = best_of(repeats, [&] { dom_size = json::parse(text).size(); });
  std::printf("%s: %.1f MB, %zu values read\n", format, mb, kept);
  std::printf("  %-38s %8.1f MB/s  %5.2f x\n", "json_cursor (the reader, with checks)", mb / cursor,
              1.0);
  std::printf("  %-38s %8.1f MB/s  %5.2f x   (%zu numbers)\n", "json_cursor, collecting only",
              mb / pull, pull / cursor, pull_numbers);
  std::printf("  %-38s %8.1f MB/s  %5.2f x   (%zu numbers)\n", "nlohmann SAX, collecting only",
              mb / sax, sax / cursor, sax_numbers);
  std::printf("  %-38s %8.1f MB/s  %5.2f x   (%zu numbers)\n", "nlohmann SAX + positions",
              mb / counted, counted / cursor, counted_numbers);
  std::printf("  %-38s %8.1f MB/s  %5.2f x   (%zu top-level items)\n", "nlohmann DOM (json::parse)",
              mb / dom, dom / cursor, dom_size);
}

}  // namespace

int main(int argc, char** argv) {
  const int frames = argc > 1 ? std::max(10, std::atoi(argv[1])) : 20000;
  std::printf(
      "bench_json: %d frames x 52 channels; best of 5 runs each; x = time over the "
      "reader's (json_cursor), in this process\n",
      frames);
  compare("Audio2Face", audio2face_text(frames), [](const std::string& text) {
    const retarget::Sequence s = retarget::parse_audio2face(text, "bench.json");
    return static_cast<size_t>(s.values.size());
  });
  compare("MediaPipe", mediapipe_text(frames), [](const std::string& text) {
    const retarget::Sequence s = retarget::parse_mediapipe(text, "bench.json");
    return static_cast<size_t>(s.values.size());
  });
  return 0;
}
