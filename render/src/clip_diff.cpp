#include "render/clip_diff.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "base/atomic_file.h"
#include "base/error.h"
#include "render/frame_sink.h"
#include "render/image_io.h"
#include "rig/error.h"

namespace render {

namespace fs = std::filesystem;

const char* frame_status_name(FrameStatus s) {
  switch (s) {
    case FrameStatus::compared:
      return "compared";
    case FrameStatus::missing:
      return "missing";
    case FrameStatus::extra:
      return "extra";
  }
  return "?";
}

std::vector<int64_t> FrameSet::numbers() const {
  std::vector<int64_t> n;
  if (kind == Kind::video) {
    for (int64_t i = 0; i < video_frames; ++i) n.push_back(i);
  } else {
    for (const auto& [k, v] : files) n.push_back(k);
  }
  return n;
}

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool is_video_path(const std::string& path) {
  const std::string e = lower(fs::path(path).extension().string());
  return e == ".mp4" || e == ".mov" || e == ".mkv" || e == ".avi" || e == ".webm";
}

bool is_image_name(const std::string& name) {
  const std::string e = lower(fs::path(name).extension().string());
  return e == ".png" || e == ".exr" || e == ".jpg" || e == ".jpeg" || e == ".tif" || e == ".tiff";
}

// A frame file's number: the digits at the end of its stem (frame_00012.png -> 12).
bool trailing_number(const std::string& name, int64_t& number) {
  const std::string stem = fs::path(name).stem().string();
  size_t i = stem.size();
  while (i > 0 && std::isdigit(static_cast<unsigned char>(stem[i - 1]))) --i;
  if (i == stem.size() || stem.size() - i > 15) return false;
  number = std::stoll(stem.substr(i));
  return true;
}

void scan_folder(FrameSet& set, const std::string& dir) {
  set.directory = dir;
  std::string ext;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    int64_t n = 0;
    if (!e.is_regular_file() || name.empty() || name[0] == '.' || !is_image_name(name) ||
        !trailing_number(name, n)) {
      continue;
    }
    auto [it, fresh] = set.files.emplace(n, e.path().string());
    if (!fresh) {
      throw rig::InputError(dir, "",
                            "two images are frame " + std::to_string(n) + ": " +
                                fs::path(it->second).filename().string() + " and " + name);
    }
    ext = fs::path(name).extension().string();
  }
  set.pattern = "frame_%05d" + (ext.empty() ? std::string(".png") : ext);
}

// A printf pattern's parts: prefix, %0Nd, suffix. False when it has no integer conversion.
bool split_pattern(const std::string& name, std::string& prefix, std::string& suffix) {
  const size_t p = name.find('%');
  if (p == std::string::npos) return false;
  size_t q = p + 1;
  while (q < name.size() && std::isdigit(static_cast<unsigned char>(name[q]))) ++q;
  if (q >= name.size() || name[q] != 'd') return false;
  prefix = name.substr(0, p);
  suffix = name.substr(q + 1);
  return true;
}

void scan_pattern(FrameSet& set, const std::string& spec) {
  const fs::path p(spec);
  std::string prefix, suffix;
  if (!split_pattern(p.filename().string(), prefix, suffix)) {
    throw rig::InputError(spec, "", "not a frame pattern (expected one %d or %05d conversion)");
  }
  const std::string dir = p.parent_path().empty() ? "." : p.parent_path().string();
  if (!fs::is_directory(dir)) throw rig::InputError(spec, "", "its folder does not exist");
  set.directory = dir;
  set.pattern = p.filename().string();
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (!e.is_regular_file() || name.size() <= prefix.size() + suffix.size() ||
        name.compare(0, prefix.size(), prefix) != 0 ||
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) {
      continue;
    }
    const std::string digits =
        name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
    if (digits.size() > 15 || !std::all_of(digits.begin(), digits.end(),
                                           [](unsigned char c) { return std::isdigit(c); })) {
      continue;
    }
    set.files.emplace(std::stoll(digits), e.path().string());
  }
}

void open_video(FrameSet& set, const std::string& path) {
  set.kind = FrameSet::Kind::video;
  set.video = path;
  VideoReader reader(path);
  set.fps = reader.fps().value();
  set.video_frames = reader.frame_count();
  if (set.video_frames <= 0) {
    Image scratch;
    while (reader.read(scratch)) ++set.video_frames;
  }
}

// A job's output folder: manifest.json's job names its frames folder, video and tracks.
void open_job(FrameSet& set, const std::string& dir) {
  const std::string manifest = (fs::path(dir) / "manifest.json").string();
  nlohmann::json m;
  try {
    std::ifstream in(manifest);
    m = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw rig::InputError(manifest, "", std::string("not a rigmap manifest: ") + e.what());
  }
  set.kind = FrameSet::Kind::job;
  const nlohmann::json outputs = m.contains("job")
                                     ? m["job"].value("outputs", nlohmann::json::object())
                                     : nlohmann::json::object();
  const std::string frames = outputs.value("frames", std::string("frames"));
  const std::string video = outputs.value("video", std::string());
  const std::string tracks = outputs.value("tracks", std::string());
  if (!frames.empty() && fs::is_directory(fs::path(dir) / frames)) {
    scan_folder(set, (fs::path(dir) / frames).string());
    set.kind = FrameSet::Kind::job;
  } else if (!video.empty() && fs::is_regular_file(fs::path(dir) / video)) {
    open_video(set, (fs::path(dir) / video).string());
  }
  if (std::ifstream clip((fs::path(dir) / "clip.json").string()); clip) {
    try {
      set.fps = nlohmann::json::parse(clip).value("fps", set.fps);
    } catch (const std::exception&) {
      // fps stays unknown; frames are paired by number regardless
    }
  }
  if (!tracks.empty() && fs::is_directory(fs::path(dir) / tracks)) {
    for (const auto& e : fs::directory_iterator(fs::path(dir) / tracks)) {
      if (e.is_regular_file() && lower(e.path().extension().string()) == ".csv") {
        set.tracks.push_back(e.path().string());
      }
    }
    std::sort(set.tracks.begin(), set.tracks.end());
  }
}

}  // namespace

FrameSet open_frame_set(const std::string& spec) {
  FrameSet set;
  set.spec = spec;
  std::error_code ec;
  if (fs::is_directory(spec, ec)) {
    if (fs::exists(fs::path(spec) / "manifest.json")) {
      open_job(set, spec);
    } else {
      set.kind = FrameSet::Kind::folder;
      scan_folder(set, spec);
    }
  } else if (fs::path(spec).filename().string().find('%') != std::string::npos) {
    set.kind = FrameSet::Kind::pattern;
    scan_pattern(set, spec);
  } else if (!fs::exists(spec, ec)) {
    throw rig::InputError(spec, "",
                          "does not exist (expected a folder of frames, a "
                          "frame_%05d.png pattern, a video or a job's output folder)");
  } else if (is_video_path(spec)) {
    open_video(set, spec);
  } else {
    set.kind = FrameSet::Kind::image;
    set.directory = fs::path(spec).parent_path().string();
    set.files.emplace(0, spec);
  }
  if (set.numbers().empty() && set.tracks.empty()) {
    throw rig::InputError(spec, "",
                          "holds no frames (expected images whose names end in their "
                          "frame number, e.g. frame_00012.png)");
  }
  return set;
}

Image read_frame(const FrameSet& set, int64_t number) {
  if (set.kind == FrameSet::Kind::video) {
    VideoReader reader(set.video);
    Image out;
    if (!reader.read_frame(number, out)) {
      throw rig::InputError(set.video, "frame " + std::to_string(number), "cannot decode it");
    }
    return out;
  }
  const auto it = set.files.find(number);
  if (it == set.files.end()) {
    throw rig::InputError(set.spec, "frame " + std::to_string(number), "no such frame");
  }
  return read_image(it->second);
}

namespace {

// Frames of one side in increasing order: files are read by any thread; a video is decoded by
// whichever thread holds its lock, forward only.
class FrameFeed {
 public:
  explicit FrameFeed(const FrameSet& set) : set_(set) {
    if (set.kind == FrameSet::Kind::video) reader_ = std::make_unique<VideoReader>(set.video);
  }
  void read(int64_t number, Image& out) {
    if (!reader_) {
      out = read_image(set_.files.at(number));
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (!reader_->read_frame(number, out)) {
      throw rig::InputError(set_.video, "frame " + std::to_string(number), "cannot decode it");
    }
  }
  bool sequential() const { return reader_ != nullptr; }

 private:
  const FrameSet& set_;
  std::unique_ptr<VideoReader> reader_;
  std::mutex mutex_;
};

// Files with the same bytes hold the same image: no need to decode them.
bool same_bytes(const std::string& a, const std::string& b, std::string& bytes_a,
                std::string& bytes_b) {
  std::error_code ec;
  const auto size = fs::file_size(a, ec);
  if (ec || size != fs::file_size(b, ec) || ec) return false;
  auto slurp = [](const std::string& path, std::string& out) {
    std::ifstream in(path, std::ios::binary);
    out.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    return static_cast<bool>(in) || in.eof();
  };
  return slurp(a, bytes_a) && slurp(b, bytes_b) && bytes_a == bytes_b;
}

}  // namespace

ClipDiff diff_clips(const FrameSet& expected, const FrameSet& actual,
                    const ClipDiffOptions& options) {
  ClipDiff result;
  const std::vector<int64_t> e = expected.numbers(), a = actual.numbers();
  std::vector<size_t> to_compare;
  {
    size_t i = 0, j = 0;
    while (i < e.size() || j < a.size()) {
      FrameDiff f;
      if (j >= a.size() || (i < e.size() && e[i] < a[j])) {
        f.frame = e[i++];
        f.status = FrameStatus::missing;
        f.reason = "missing from the actual frames";
      } else if (i >= e.size() || a[j] < e[i]) {
        f.frame = a[j++];
        f.status = FrameStatus::extra;
        f.reason = "not in the expected frames";
      } else {
        f.frame = e[i++];
        ++j;
        to_compare.push_back(result.frames.size());
      }
      if (f.status != FrameStatus::compared) {
        f.verdict = options.fail_missing ? Verdict::fail : Verdict::warn;
      }
      result.frames.push_back(f);
    }
  }
  FrameFeed fe(expected), fa(actual);
  int threads =
      options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::clamp(threads, 1, std::max(1, static_cast<int>(to_compare.size())));
  std::atomic<size_t> next{0};
  std::mutex order;  // a video side is decoded in increasing frame order
  std::exception_ptr error;
  std::mutex error_mutex;
  const bool sequential = fe.sequential() || fa.sequential();
  auto work = [&] {
    Image ie, ia;
    std::string bytes_e, bytes_a;
    for (;;) {
      size_t k;
      bool same = false;
      try {
        if (sequential) {
          std::lock_guard<std::mutex> lock(order);
          k = next++;
          if (k >= to_compare.size()) return;
          const int64_t n = result.frames[to_compare[k]].frame;
          fe.read(n, ie);
          fa.read(n, ia);
        } else {
          k = next++;
          if (k >= to_compare.size()) return;
          const int64_t n = result.frames[to_compare[k]].frame;
          const std::string& pe = expected.files.at(n);
          const std::string& pa = actual.files.at(n);
          same = same_bytes(pe, pa, bytes_e, bytes_a);
          if (same) {
            read_image_size(pe, ie.width, ie.height);
          } else {
            fe.read(n, ie);
            fa.read(n, ia);
          }
        }
        FrameDiff& f = result.frames[to_compare[k]];
        if (same) {
          f.stats = ImageDiffStats{};
          f.stats.width = ie.width;
          f.stats.height = ie.height;
          continue;
        }
        f.stats = compare_images(ie, ia, options.thresholds);
        f.verdict = f.stats.verdict;
        f.reason = f.stats.reason;
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = to_compare.size();
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);

  for (const FrameDiff& f : result.frames) {
    if (f.status == FrameStatus::missing) ++result.missing;
    if (f.status == FrameStatus::extra) ++result.extra;
    if (f.status == FrameStatus::compared) {
      ++result.compared;
      if (f.verdict == Verdict::fail) ++result.failed;
      if (f.verdict == Verdict::warn) ++result.warned;
      if (f.verdict == Verdict::pass) ++result.passed;
    }
    result.verdict = std::max(result.verdict, f.verdict);
  }
  return result;
}

namespace {

void copy_file_to(const std::string& from, const std::string& to) {
  rigmap::AtomicFile file(to, rigmap::AtomicFile::Writer::kExternal);
  std::error_code ec;
  fs::copy_file(from, file.temporary_path(), fs::copy_options::overwrite_existing, ec);
  if (ec) throw rigmap::StageError("cannot copy " + from + " to " + to + ": " + ec.message());
  file.commit();
}

}  // namespace

void bless_frames(const FrameSet& actual, const std::string& reference) {
  std::error_code ec;
  const bool pattern_ref = fs::path(reference).filename().string().find('%') != std::string::npos;
  const bool file_ref = !pattern_ref && !fs::is_directory(reference, ec) &&
                        (is_video_path(reference) || is_image_name(reference));
  if (file_ref) {
    const bool video_ref = is_video_path(reference);
    if (video_ref != (actual.kind == FrameSet::Kind::video)) {
      throw rig::InputError(reference, "",
                            video_ref ? "a video reference is blessed from a video only"
                                      : "an image reference is blessed from one image");
    }
    if (!video_ref && actual.files.size() != 1) {
      throw rig::InputError(
          reference, "",
          "one image cannot hold " + std::to_string(actual.files.size()) + " frames");
    }
    copy_file_to(video_ref ? actual.video : actual.files.begin()->second, reference);
    return;
  }
  // A folder (or the folder of a pattern): build the new one beside it, then exchange.
  const fs::path dir = pattern_ref ? fs::path(reference).parent_path() : fs::path(reference);
  std::string pattern = pattern_ref ? fs::path(reference).filename().string() : std::string();
  if (pattern.empty() && fs::is_directory(dir, ec)) {
    FrameSet old;
    scan_folder(old, dir.string());
    if (!old.files.empty()) pattern = old.pattern;
  }
  if (pattern.empty()) pattern = actual.pattern.empty() ? "frame_%05d.png" : actual.pattern;
  const fs::path parent = dir.parent_path().empty() ? fs::path(".") : dir.parent_path();
  fs::create_directories(parent);
  const fs::path target = parent / dir.filename();
  rigmap::replace_folder_atomically(target.string(), [&](const std::string& fresh) {
    // The old folder's other files (not frames of the reference) are kept.
    if (fs::is_directory(target, ec)) {
      FrameSet old;
      scan_folder(old, target.string());
      for (const auto& e : fs::directory_iterator(target)) {
        bool frame = false;
        for (const auto& [n, path] : old.files) frame = frame || fs::path(path) == e.path();
        if (!frame && e.is_regular_file())
          fs::copy_file(e.path(), fs::path(fresh) / e.path().filename());
      }
    }
    const std::string ext = lower(fs::path(pattern).extension().string());
    const std::vector<int64_t> numbers = actual.numbers();
    std::unique_ptr<VideoReader> reader;
    if (actual.kind == FrameSet::Kind::video) reader = std::make_unique<VideoReader>(actual.video);
    Image image;
    for (int64_t n : numbers) {
      const std::string to = (fs::path(fresh) / format_frame_name(pattern, n)).string();
      if (reader) {
        if (!reader->read_frame(n, image)) throw rig::InputError(actual.video, "", "cannot decode");
        write_image(image, to);
      } else if (lower(fs::path(actual.files.at(n)).extension().string()) == ext) {
        copy_file_to(actual.files.at(n), to);
      } else {
        write_image(read_image(actual.files.at(n)), to);
      }
    }
  });
}

}  // namespace render
