#pragma once
// How the pipeline says what it does: lines and progress go to GlobalOptions::reporter, which the
// front door provides (the command line draws a bar or log lines on stderr; Python hands them to
// a callback or stderr). Nothing here writes to a stream.

#include <cstdint>
#include <memory>
#include <string>

#include "pipeline/global.h"

namespace pipeline {

// The progress of one piece of work, as the front door shows it.
class ProgressMeter {
 public:
  virtual ~ProgressMeter() = default;
  // `done` of the total units are complete.
  virtual void update(int64_t done) = 0;
  // The work is over (a summary line, once).
  virtual void finish() = 0;
};

class Reporter {
 public:
  virtual ~Reporter() = default;
  // A line of what is being done ("fit: ...", "rigmap: ..."), as written: the command line puts
  // it on stderr.
  virtual void note(const std::string& line) = 0;
  // A line of a result (the diff's summary and its frames): the command line puts it on stdout.
  virtual void result(const std::string& line) = 0;
  // A meter for `total` units (`unit`, plural: "frames", "runs") of the work `label`.
  virtual std::unique_ptr<ProgressMeter> progress(const std::string& label, int64_t total,
                                                  const std::string& unit) = 0;
};

// global.reporter's note(line) unless quiet (or no reporter).
void say(const GlobalOptions& global, const std::string& line);
// global.reporter's result(line) unless quiet (or no reporter).
void say_result(const GlobalOptions& global, const std::string& line);

// A meter from global.reporter for the length of a piece of work; does nothing when quiet or
// without a reporter. Unwound by an exception, it ends without the summary.
class Progress {
 public:
  Progress(const GlobalOptions& global, const std::string& label, int64_t total,
           const std::string& unit = "frames");
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  void update(int64_t done);
  void finish();

 private:
  std::unique_ptr<ProgressMeter> meter_;
  bool finished_ = false;
};

// "1:05" / "12.3 s" style durations for humans.
std::string format_duration(double seconds);

}  // namespace pipeline
