#include "pipeline/report.h"

#include <cmath>
#include <cstdio>

namespace pipeline {

void say(const GlobalOptions& global, const std::string& line) {
  if (!global.quiet && global.reporter) global.reporter->note(line);
}

void say_result(const GlobalOptions& global, const std::string& line) {
  if (!global.quiet && global.reporter) global.reporter->result(line);
}

Progress::Progress(const GlobalOptions& global, const std::string& label, int64_t total,
                   const std::string& unit) {
  if (!global.quiet && global.reporter) meter_ = global.reporter->progress(label, total, unit);
}

// Unwound by an exception: the meter goes without its summary.
Progress::~Progress() = default;

void Progress::update(int64_t done) {
  if (meter_ && !finished_) meter_->update(done);
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (meter_) meter_->finish();
}

std::string format_duration(double seconds) {
  char text[32];
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  if (seconds < 60.0) {
    std::snprintf(text, sizeof text, "%.1f s", seconds);
  } else {
    const long whole = std::lround(seconds);
    if (whole >= 3600) {
      std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", whole / 3600, (whole / 60) % 60,
                    whole % 60);
    } else {
      std::snprintf(text, sizeof text, "%ld:%02ld", whole / 60, whole % 60);
    }
  }
  return text;
}

}  // namespace pipeline
