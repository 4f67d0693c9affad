#include "render/frame_sink.h"

#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <exception>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "base/error.h"

namespace render {

Rational fps_to_rational(double fps) {
  if (!(fps > 0.0) || !std::isfinite(fps)) {
    throw rigmap::InputError("", "frame rate", "found " + std::to_string(fps) + ", expected > 0");
  }
  for (int base : {24, 30, 48, 60, 120, 240}) {
    const double ntsc = base * 1000.0 / 1001.0;
    if (std::abs(fps - ntsc) < 2e-3) return {base * 1000, 1001};
  }
  // Best fraction with a small denominator (exact for integer and half rates).
  Rational best{static_cast<int>(std::lround(fps)), 1};
  double best_error = std::abs(fps - best.num);
  for (int den = 2; den <= 1001 && best_error > 1e-9; ++den) {
    const long num = std::lround(fps * den);
    const double error = std::abs(fps - static_cast<double>(num) / den);
    if (error < best_error - 1e-12) {
      best = {static_cast<int>(num), den};
      best_error = error;
    }
  }
  if (best.num < 1) best = {1, std::max(1, static_cast<int>(std::lround(1.0 / fps)))};
  return best;
}

std::string format_frame_name(const std::string& pattern, int64_t frame) {
  char name[1024];
  const int n = std::snprintf(name, sizeof name, pattern.c_str(), static_cast<long long>(frame));
  if (n < 0 || n >= static_cast<int>(sizeof name)) {
    throw rigmap::InputError("", "frame name pattern", "'" + pattern + "' gives no file name");
  }
  return name;
}

namespace {

// Accepts exactly one conversion %d / %0Nd (made %lld for 64-bit frames) and no other '%'.
std::string checked_pattern(const std::string& pattern) {
  std::string out;
  int conversions = 0;
  for (size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') {
      out += pattern[i];
      continue;
    }
    if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
      out += "%%";
      ++i;
      continue;
    }
    size_t j = i + 1;
    while (j < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[j]))) ++j;
    if (j >= pattern.size() || pattern[j] != 'd') {
      throw rigmap::InputError("", "frame name pattern",
                               "'" + pattern + "': expected one %d or %05d conversion");
    }
    out += pattern.substr(i, j - i) + "lld";
    ++conversions;
    i = j;
  }
  if (conversions != 1) {
    throw rigmap::InputError("", "frame name pattern",
                             "'" + pattern + "': expected exactly one %d or %05d conversion");
  }
  if (pattern.find('/') != std::string::npos) {
    throw rigmap::InputError("", "frame name pattern", "'" + pattern + "' must be a file name");
  }
  return out;
}

class ImageSequenceSink : public FrameSink {
 public:
  explicit ImageSequenceSink(const ImageSequenceOptions& options)
      : options_(options), pattern_(checked_pattern(options.pattern)) {
    // Check the extension now rather than on the first frame.
    const std::string probe = format_frame_name(pattern_, 0);
    const std::string ext = std::filesystem::path(probe).extension().string();
    if (ext != ".png" && ext != ".exr" && ext != ".jpg" && ext != ".jpeg") {
      throw rigmap::InputError("", "frame name pattern",
                               "'" + options.pattern + "': extension must be .png, .exr or .jpg");
    }
    std::error_code ec;
    std::filesystem::create_directories(options.directory.empty() ? "." : options.directory, ec);
    if (ec) {
      throw std::runtime_error("cannot create directory '" + options.directory +
                               "': " + ec.message());
    }
  }

  void write(const Image& image, int64_t frame) override {
    if (finished_) throw std::logic_error("image sequence: write after finish");
    const std::string name = format_frame_name(pattern_, frame);
    const std::string path = options_.directory.empty()
                                 ? name
                                 : (std::filesystem::path(options_.directory) / name).string();
    write_image(image, path, options_.write);
  }
  void finish() override { finished_ = true; }

 private:
  ImageSequenceOptions options_;
  std::string pattern_;
  bool finished_ = false;
};

class ThreadedSink : public FrameSink {
 public:
  ThreadedSink(std::unique_ptr<FrameSink> sink, int depth)
      : sink_(std::move(sink)), depth_(std::max(1, depth)) {
    worker_ = std::thread([this] { run(); });
  }
  ~ThreadedSink() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    ready_.notify_all();
    if (worker_.joinable()) worker_.join();
  }

  void write(const Image& image, int64_t frame) override {
    std::unique_lock<std::mutex> lock(mutex_);
    space_.wait(lock, [&] { return error_ || static_cast<int>(queue_.size()) < depth_; });
    rethrow_locked();
    Item item;
    if (!free_.empty()) {  // reuse a frame buffer: no allocation per frame in steady state
      item.image = std::move(free_.back());
      free_.pop_back();
    }
    item.image.resize(image.width, image.height);
    item.image.pixels.assign(image.pixels.begin(), image.pixels.end());
    item.frame = frame;
    queue_.push_back(std::move(item));
    lock.unlock();
    ready_.notify_one();
  }

  void finish() override {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      draining_ = true;
    }
    ready_.notify_all();
    if (worker_.joinable()) worker_.join();
    std::lock_guard<std::mutex> lock(mutex_);
    rethrow_locked();
    sink_->finish();
  }

 private:
  struct Item {
    Image image;
    int64_t frame = 0;
  };

  void rethrow_locked() {
    if (error_) {
      std::exception_ptr e = error_;
      std::rethrow_exception(e);
    }
  }

  void run() {
    for (;;) {
      Item item;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        ready_.wait(lock, [&] { return stop_ || draining_ || !queue_.empty(); });
        if (queue_.empty() || stop_) return;
        item = std::move(queue_.front());
        queue_.pop_front();
      }
      try {
        sink_->write(item.image, item.frame);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex_);
        error_ = std::current_exception();
        queue_.clear();
        space_.notify_all();
        return;
      }
      {
        std::lock_guard<std::mutex> lock(mutex_);
        free_.push_back(std::move(item.image));
      }
      space_.notify_one();
    }
  }

  std::unique_ptr<FrameSink> sink_;
  int depth_;
  std::mutex mutex_;
  std::condition_variable ready_, space_;
  std::deque<Item> queue_;
  std::vector<Image> free_;
  std::exception_ptr error_;
  bool stop_ = false, draining_ = false;
  std::thread worker_;
};

}  // namespace

std::unique_ptr<FrameSink> make_image_sequence_sink(const ImageSequenceOptions& options) {
  return std::make_unique<ImageSequenceSink>(options);
}

std::unique_ptr<FrameSink> make_threaded_sink(std::unique_ptr<FrameSink> sink, int queue_depth) {
  return std::make_unique<ThreadedSink>(std::move(sink), queue_depth);
}

}  // namespace render
