// CSV reading speed: a 20,000-frame x 52-channel take (about 10 MB, values written with six
// decimals as trackers write them) read by rigmap's CSV reader (read_csv) and by the front door
// that every command uses (read_sequence: format sniffing and auto scale on top), against a
// baseline run in the same process on the same file: reading its bytes and converting every
// cell with std::from_chars, no checks (the floor of any reader). Prints MB/s, the ratios and
// whether the goal (200 MB/s) is met; fails only when a reader's values differ from the
// baseline's.
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "sequence/csv.h"
#include "sequence/sequence_io.h"

namespace fs = std::filesystem;

namespace {

constexpr int kFrames = 20000;
constexpr int kChannels = 52;
constexpr int kRepeats = 10;

template <typename F>
double best_seconds(F f) {
  double best = 1e9;
  for (int k = 0; k < kRepeats; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

// A take whose channels are smooth curves in [0, 1], ARKit's names.
std::string make_take() {
  std::string text = "frame";
  for (int j = 0; j < kChannels; ++j) text += ",shape" + std::to_string(j);
  text += '\n';
  char cell[32];
  for (int r = 0; r < kFrames; ++r) {
    text += std::to_string(r);
    for (int j = 0; j < kChannels; ++j) {
      const unsigned h = static_cast<unsigned>(r * 2654435761u + j * 40503u) >> 8;
      std::snprintf(cell, sizeof cell, ",%.6f", (h % 1000000) / 1e6);
      text += cell;
    }
    text += '\n';
  }
  return text;
}

// The baseline: the file's bytes, then every cell after the header through std::from_chars.
std::vector<double> baseline_read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string text(static_cast<size_t>(fs::file_size(path)), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  std::vector<double> values;
  values.reserve(static_cast<size_t>(kFrames) * kChannels);
  const char* p = text.data() + text.find('\n') + 1;
  const char* end = text.data() + text.size();
  while (p < end) {
    p = std::find(p, end, ',') + 1;  // past the frame number
    for (int j = 0; j < kChannels; ++j) {
      double v = 0.0;
      p = std::from_chars(p, end, v).ptr + 1;
      values.push_back(v);
    }
  }
  return values;
}

}  // namespace

int main() {
  const fs::path path =
      fs::temp_directory_path() / ("bench_csv_" + std::to_string(getpid()) + ".csv");
  {
    std::ofstream out(path, std::ios::binary);
    out << make_take();
  }
  const double mb = static_cast<double>(fs::file_size(path)) / 1e6;

  std::vector<double> floor_values;
  retarget::Sequence csv, front;
  retarget::ReadOptions sequence_options;
  sequence_options.scale = retarget::kAutoScale;  // what the commands read with
  (void)baseline_read(path.string());             // warm the page cache
  const double floor = best_seconds([&] { floor_values = baseline_read(path.string()); });
  const double reader = best_seconds([&] { csv = retarget::read_csv(path.string()); });
  const double door =
      best_seconds([&] { front = retarget::read_sequence(path.string(), sequence_options); });
  fs::remove(path);

  bool same =
      csv.num_frames() == kFrames && csv.num_channels() == kChannels && front.values == csv.values;
  for (int r = 0; same && r < kFrames; ++r)
    for (int j = 0; same && j < kChannels; ++j)
      same = csv.values(r, j) == floor_values[static_cast<size_t>(r) * kChannels + j];

  std::printf("bench_csv: %d frames x %d channels, %.1f MB; same values as the baseline: %s\n",
              kFrames, kChannels, mb, same ? "yes" : "NO");
  std::printf("  baseline (bytes + from_chars, no checks): %.3f s, %6.0f MB/s\n", floor,
              mb / floor);
  std::printf(
      "  read_csv:                                 %.3f s, %6.0f MB/s, %.2fx the baseline's time\n",
      reader, mb / reader, reader / floor);
  std::printf(
      "  read_sequence (sniff + auto scale):       %.3f s, %6.0f MB/s, %.2fx the baseline's time\n",
      door, mb / door, door / floor);
  std::printf("  goal >= 200 MB/s (read_sequence): %s\n", mb / door >= 200 ? "met" : "NOT met");
  return same ? 0 : 1;
}
