#include "progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace cli {

Progress::Progress(std::string label, int64_t total, bool quiet, std::FILE* out)
    : Progress(std::move(label), total, quiet, out, isatty(fileno(out)) != 0) {}

Progress::Progress(std::string label, int64_t total, bool quiet, std::FILE* out, bool interactive)
    : label_(std::move(label)),
      total_(std::max<int64_t>(total, 0)),
      quiet_(quiet),
      interactive_(interactive),
      out_(out),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

Progress::~Progress() {
  // A bar left half drawn (an exception unwound past us) still ends its line.
  if (!finished_ && interactive_ && !quiet_ && done_ > 0) std::fputc('\n', out_);
}

double Progress::elapsed_seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::update(int64_t done) {
  done_ = std::min(done, total_);
  if (quiet_ || finished_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if (interactive_) {
    if (since < 0.2 && done_ < total_) return;
  } else {
    const int64_t step = std::max<int64_t>(1, total_ / 10);
    if (since < 5.0 && done_ - last_logged_done_ < step) return;
    last_logged_done_ = done_;
  }
  last_print_ = now;
  print(false);
}

void Progress::print(bool final_line) {
  const double elapsed = elapsed_seconds();
  const double rate = elapsed > 0 ? done_ / elapsed : 0.0;
  const double left = rate > 0 ? (total_ - done_) / rate : NAN;
  if (final_line) {
    if (interactive_) std::fputs("\r\033[K", out_);
    std::fprintf(out_, "%s: %lld %s in %s, %.1f %s/s\n", label_.c_str(),
                 static_cast<long long>(done_), unit_.c_str(), format_duration(elapsed).c_str(),
                 rate, unit_.c_str());
  } else if (interactive_) {
    const int width = 30;
    const int filled = total_ > 0 ? static_cast<int>(width * done_ / total_) : width;
    std::string bar(filled, '#');
    bar.resize(width, '.');
    std::fprintf(out_, "\r\033[K%s [%s] %lld/%lld  %.1f %s/s  %s left", label_.c_str(), bar.c_str(),
                 static_cast<long long>(done_), static_cast<long long>(total_), rate, unit_.c_str(),
                 format_duration(left).c_str());
  } else {
    std::fprintf(out_, "%s: %lld/%lld %s (%.0f%%), %.1f %s/s, %s left\n", label_.c_str(),
                 static_cast<long long>(done_), static_cast<long long>(total_), unit_.c_str(),
                 total_ > 0 ? 100.0 * done_ / total_ : 100.0, rate, unit_.c_str(),
                 format_duration(left).c_str());
  }
  std::fflush(out_);
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (!quiet_) print(true);
}

namespace {

class TerminalMeter : public pipeline::ProgressMeter {
 public:
  TerminalMeter(const std::string& label, int64_t total, const std::string& unit)
      : progress_(label, total, false) {
    progress_.set_unit(unit);
  }
  void update(int64_t done) override { progress_.update(done); }
  void finish() override { progress_.finish(); }

 private:
  Progress progress_;
};

class TerminalReporter : public pipeline::Reporter {
 public:
  void note(const std::string& line) override { std::fprintf(stderr, "%s\n", line.c_str()); }
  void result(const std::string& line) override { std::printf("%s\n", line.c_str()); }
  std::unique_ptr<pipeline::ProgressMeter> progress(const std::string& label, int64_t total,
                                                    const std::string& unit) override {
    return std::make_unique<TerminalMeter>(label, total, unit);
  }
};

}  // namespace

pipeline::Reporter& terminal_reporter() {
  static TerminalReporter reporter;
  return reporter;
}

}  // namespace cli
