#pragma once
// Progress on long work: a bar with frames done, frames/s and time left on a terminal; plain
// periodic lines when the stream is not a terminal (farm logs); nothing with --quiet. The
// pipeline's lines and progress reach them through terminal_reporter().

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>

#include "pipeline/report.h"

namespace cli {

class Progress {
 public:
  // label: what is being done ("render"); total: frames to do; quiet: print nothing.
  // interactive: draw a bar (default: whether `out` is a terminal).
  Progress(std::string label, int64_t total, bool quiet, std::FILE* out = stderr);
  Progress(std::string label, int64_t total, bool quiet, std::FILE* out, bool interactive);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Reports that `done` of the total frames are complete. Cheap: prints at most every 0.2 s on a
  // terminal and every 5 s (or each 10 % of the total) in a log.
  void update(int64_t done);
  // Prints the closing summary once ("render: 240 frames in 4.1 s, 58.5 frames/s").
  void finish();
  double elapsed_seconds() const;
  // What is counted, in the plural ("frames" unless set: `eval` counts "runs").
  void set_unit(std::string unit) { unit_ = std::move(unit); }

 private:
  void print(bool final_line);
  std::string label_;
  std::string unit_ = "frames";
  int64_t total_;
  int64_t done_ = 0;
  bool quiet_;
  bool interactive_;
  bool finished_ = false;
  std::FILE* out_;
  std::chrono::steady_clock::time_point start_, last_print_;
  int64_t last_logged_done_ = 0;
};

using pipeline::format_duration;

// The command line's pipeline::Reporter: notes on stderr, results on stdout, progress as a
// Progress on stderr (a bar on a terminal, log lines otherwise).
pipeline::Reporter& terminal_reporter();

}  // namespace cli
