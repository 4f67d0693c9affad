#include "render/diff_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "base/atomic_file.h"
#include "render/frame_sink.h"
#include "render/image_io.h"
#include "render/plot.h"
#include "render/svg.h"
#include "rig/error.h"

namespace render {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Maximum frames in failing.mp4 (the first failing frames in frame order).
constexpr int kMaxVideoFrames = 120;

void write_text(const std::string& path, const std::string& text) {
  rigmap::write_file_atomically(path, [&](std::ostream& out) { out << text; });
}

// HTML and XML text and attributes.
std::string escape(const std::string& s) { return xml_escape(s); }

std::string num(double v, const char* f = "%.6g") {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string frame_file(int64_t n) {
  char b[64];
  std::snprintf(b, sizeof b, "frame_%05lld.png", static_cast<long long>(n));
  return b;
}

std::string frame_name(int64_t n) {
  char b[64];
  std::snprintf(b, sizeof b, "frame %05lld", static_cast<long long>(n));
  return b;
}

const char* kChannel = "RGBA";

std::string figures_text(const ImageDiffStats& s) {
  if (s.size_mismatch) return s.reason;
  std::ostringstream o;
  o << "mean " << num(s.mean_error) << ", RMS " << num(s.rms_error) << ", PSNR "
    << num(s.psnr, "%.2f") << " dB, max " << num(s.max_error) << " at (" << s.max_x << ", "
    << s.max_y << ", " << kChannel[std::clamp(s.max_channel, 0, 3)] << "), "
    << num(100.0 * s.fail_share, "%.4g") << "% of pixels over -fail, SSIM " << num(s.ssim, "%.5f");
  return o.str();
}

std::string thresholds_text(const DiffThresholds& t) {
  std::string s = "-fail " + num(t.fail) + " -failpercent " + num(t.fail_percent);
  if (std::isfinite(t.hard_fail)) s += " -hardfail " + num(t.hard_fail);
  if (t.allow_failures > 0) s += " -allowfailures " + std::to_string(t.allow_failures);
  s += " -warn " + num(t.warn) + " -warnpercent " + num(t.warn_percent);
  if (std::isfinite(t.hard_warn)) s += " -hardwarn " + num(t.hard_warn);
  return s;
}

// Reads frames of one side in increasing frame order (a video decodes forward once).
class SideReader {
 public:
  explicit SideReader(const FrameSet& set) : set_(set) {}
  Image read(int64_t n) {
    if (set_.kind != FrameSet::Kind::video) return read_image(set_.files.at(n));
    if (!video_) video_ = std::make_unique<VideoReader>(set_.video);
    Image out;
    if (!video_->read_frame(n, out)) {
      throw rig::InputError(set_.video, "frame " + std::to_string(n), "cannot decode it");
    }
    return out;
  }

 private:
  const FrameSet& set_;
  std::unique_ptr<VideoReader> video_;
};

const char* kStyle = R"(
body{font-family:sans-serif;margin:16px;background:#fafafa;color:#222}
h1 .pass,.v-pass{color:#1a7f37} h1 .warn,.v-warn{color:#9a6700} h1 .fail,.v-fail{color:#cf222e}
table{border-collapse:collapse;margin:8px 0} td,th{border:1px solid #ccc;padding:4px 6px;vertical-align:top;font-size:13px}
th{background:#eee} tr.fail td:first-child{border-left:4px solid #cf222e} tr.warn td:first-child{border-left:4px solid #bf8700}
tr.pass td:first-child{border-left:4px solid #1a7f37} img.frame,img.diff,img.heat{width:256px;image-rendering:pixelated} img.frame{cursor:pointer}
code{background:#eee;padding:2px 4px} .hint{background:#fff8c5;padding:6px;border:1px solid #d4a72c}
button{margin-top:4px} .which{font-size:12px;color:#555;margin-left:6px} .fig{white-space:pre-line;max-width:260px}
)";

// Swaps expected and actual on a click of the toggle and while hovering; with #selftest in the
// address, checks the page itself and writes what it found into the page and its title.
const char* kScript = R"(
function show(cell, which){
  var img = cell.querySelector('img.frame'); if(!img) return;
  img.setAttribute('src', img.dataset[which]);
  cell.dataset.showing = which;
  cell.querySelector('.which').textContent = which;
  cell.querySelector('button.toggle').textContent = which == 'actual' ? 'show expected' : 'show actual';
}
document.querySelectorAll('td.swap').forEach(function(cell){
  var b = cell.querySelector('button.toggle');
  b.addEventListener('click', function(){ show(cell, cell.dataset.showing == 'actual' ? 'expected' : 'actual'); cell.dataset.pinned = cell.dataset.showing; });
  var img = cell.querySelector('img.frame');
  img.addEventListener('mouseenter', function(){ show(cell, cell.dataset.showing == 'actual' ? 'expected' : 'actual'); });
  img.addEventListener('mouseleave', function(){ show(cell, cell.dataset.pinned || 'actual'); });
});
document.body.dataset.scripts = 'ran';
function selftest(){
  var r = {scripts: true, images: 0, broken: [], rows: 0, worst_first: true, first_frame: null, toggle: 'no toggle'};
  Array.prototype.forEach.call(document.images, function(img){
    r.images++; if(!(img.complete && img.naturalWidth > 0)) r.broken.push(img.getAttribute('src'));
  });
  var rank = {fail: 2, warn: 1, pass: 0};
  var rows = document.querySelectorAll('#frames tbody tr');
  r.rows = rows.length;
  if(rows.length){
    var f = rows[0]; r.first_frame = Number(f.dataset.frame);
    rows.forEach(function(row){
      var a = rank[row.dataset.verdict], b = rank[f.dataset.verdict];
      if(a > b || (a == b && Number(row.dataset.rms) > Number(f.dataset.rms))) r.worst_first = false;
    });
  }
  var cell = document.querySelector('td.swap');
  if(cell){
    var img = cell.querySelector('img.frame'), b = cell.querySelector('button.toggle');
    var before = img.getAttribute('src'); b.click(); var after = img.getAttribute('src'); b.click();
    var back = img.getAttribute('src');
    r.toggle = (before == img.dataset.actual && after == img.dataset.expected && back == before && after != before) ? 'swaps' : 'broken: ' + before + ' -> ' + after + ' -> ' + back;
  }
  var ok = r.scripts && r.broken.length == 0 && r.worst_first && (r.toggle == 'swaps' || !cell);
  var pre = document.createElement('pre'); pre.id = 'selftest'; pre.dataset.result = ok ? 'ok' : 'failed';
  pre.textContent = JSON.stringify(r); document.body.appendChild(pre);
  document.title = 'selftest ' + (ok ? 'ok' : 'failed');
}
if(location.hash == '#selftest'){ if(document.readyState == 'complete') selftest(); else window.addEventListener('load', selftest); }
)";

}  // namespace

std::vector<size_t> worst_first(const ClipDiff& diff) {
  std::vector<size_t> order(diff.frames.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  auto measured = [](const FrameDiff& f) {
    return f.status == FrameStatus::compared && !f.stats.size_mismatch;
  };
  std::stable_sort(order.begin(), order.end(), [&](size_t i, size_t j) {
    const FrameDiff& a = diff.frames[i];
    const FrameDiff& b = diff.frames[j];
    if (a.verdict != b.verdict) return a.verdict > b.verdict;
    if (measured(a) != measured(b)) return measured(a);
    if (measured(a)) {
      if (a.stats.rms_error != b.stats.rms_error) return a.stats.rms_error > b.stats.rms_error;
      if (a.stats.max_error != b.stats.max_error) return a.stats.max_error > b.stats.max_error;
      if (a.stats.fail_share != b.stats.fail_share) return a.stats.fail_share > b.stats.fail_share;
    }
    return a.frame < b.frame;
  });
  return order;
}

DiffReportFiles write_diff_report(const FrameSet& expected, const FrameSet& actual,
                                  const ClipDiff& diff, const std::vector<DiffReportTrack>& tracks,
                                  const DiffReportOptions& options) {
  DiffReportFiles files;
  const fs::path out(options.out_dir);
  const std::vector<size_t> order = worst_first(diff);
  if (!order.empty()) files.worst_frame = diff.frames[order.front()].frame;

  // JUnit
  if (!options.junit_path.empty()) {
    int cases = 0, failures = 0, skipped = 0;
    std::ostringstream cs;
    for (const FrameDiff& f : diff.frames) {
      ++cases;
      cs << "    <testcase classname=\"rigmap.diff.frames\" name=\"" << frame_name(f.frame)
         << "\" time=\"0\">\n";
      const std::string figures =
          f.status == FrameStatus::compared ? figures_text(f.stats) : f.reason;
      if (f.verdict == Verdict::fail) {
        ++failures;
        cs << "      <failure type=\"" << frame_status_name(f.status) << "\" message=\""
           << escape(f.reason) << "\">" << escape(figures) << "</failure>\n";
      } else if (f.status != FrameStatus::compared) {
        ++skipped;
        cs << "      <skipped message=\"" << escape(f.reason) << "\"/>\n";
      } else {
        cs << "      <system-out>"
           << escape(std::string(verdict_name(f.verdict)) +
                     (f.reason.empty() ? "" : ": " + f.reason) + "; " + figures)
           << "</system-out>\n";
      }
      cs << "    </testcase>\n";
    }
    for (const DiffReportTrack& tr : tracks) {
      ++cases;
      cs << "    <testcase classname=\"rigmap.diff.tracks\" name=\"" << escape(tr.name)
         << "\" time=\"0\">\n";
      if (tr.verdict == Verdict::fail) {
        ++failures;
        cs << "      <failure type=\"track\" message=\"" << escape(tr.reason) << "\">";
        for (const auto& c : tr.channels) {
          if (c.first_failing_frame >= 0) {
            cs << escape(c.name + ": max |diff| " + num(c.max_abs) + " at frame " +
                         std::to_string(c.max_frame) + ", first over " + num(tr.tolerance) +
                         " at frame " + std::to_string(c.first_failing_frame))
               << "\n";
          }
        }
        cs << "</failure>\n";
      }
      cs << "    </testcase>\n";
    }
    std::ostringstream x;
    x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<testsuites name=\"rigmap diff\" tests=\"" << cases << "\" failures=\"" << failures
      << "\" skipped=\"" << skipped << "\">\n"
      << "  <testsuite name=\"" << escape("rigmap diff " + expected.spec + " " + actual.spec)
      << "\" tests=\"" << cases << "\" failures=\"" << failures << "\" errors=\"0\" skipped=\""
      << skipped << "\">\n"
      << cs.str() << "  </testsuite>\n</testsuites>\n";
    if (!fs::path(options.junit_path).parent_path().empty()) {
      fs::create_directories(fs::path(options.junit_path).parent_path());
    }
    write_text(options.junit_path, x.str());
    files.junit = options.junit_path;
  }

  if (options.out_dir.empty()) return files;
  fs::create_directories(out);

  // Which frames get images: the worst compared ones.
  std::vector<size_t> shown;
  for (size_t i : order) {
    if (diff.frames[i].status != FrameStatus::compared) continue;
    if (diff.frames[i].verdict == Verdict::pass) break;  // rows are worst first
    if (options.image_frames > 0 && static_cast<int>(shown.size()) >= options.image_frames) break;
    shown.push_back(i);
  }
  std::vector<bool> has_images(diff.frames.size(), false);
  for (size_t i : shown) has_images[i] = true;
  files.frames_with_images = static_cast<int>(shown.size());
  double heat_max = 1.0 / 255.0;
  for (size_t i : shown) {
    if (!diff.frames[i].stats.size_mismatch) {
      heat_max = std::max(heat_max, diff.frames[i].stats.max_error);
    }
  }
  if (!shown.empty()) {
    for (const char* d : {"expected", "actual", "diff", "heat"}) fs::create_directories(out / d);
    std::vector<size_t> by_number = shown;
    std::sort(by_number.begin(), by_number.end());  // frames are in increasing number order
    SideReader re(expected), ra(actual);
    ImageWriteOptions fast;
    fast.png_compression = 1;
    for (size_t i : by_number) {
      const FrameDiff& f = diff.frames[i];
      const Image ie = re.read(f.frame), ia = ra.read(f.frame);
      const std::string name = frame_file(f.frame);
      write_image(ie, (out / "expected" / name).string(), fast);
      write_image(ia, (out / "actual" / name).string(), fast);
      if (!f.stats.size_mismatch) {
        write_image(abs_diff_image(ie, ia, options.diff_scale), (out / "diff" / name).string(),
                    fast);
        write_image(heat_map_image(ie, ia, heat_max), (out / "heat" / name).string(), fast);
      }
    }
    write_image(heat_scale_image(heat_max, 640, 56), (out / "heat_scale.png").string());
  }

  // The error over the clip.
  bool plotted = false;
  {
    PlotSeries rms{"RMS error", {}, {}, {}}, mx{"max error", {}, {}, {}};
    for (const FrameDiff& f : diff.frames) {
      if (f.status != FrameStatus::compared || f.stats.size_mismatch) continue;
      rms.x.push_back(static_cast<double>(f.frame));
      rms.y.push_back(f.stats.rms_error);
      mx.x.push_back(static_cast<double>(f.frame));
      mx.y.push_back(f.stats.max_error);
    }
    if (!rms.x.empty()) {
      std::vector<PlotSeries> series = {mx, rms};
      if (options.thresholds.fail > 1e-5 && options.thresholds.fail < 1) {
        series.push_back({"-fail threshold",
                          {rms.x.front(), rms.x.back() + (rms.x.size() == 1 ? 1 : 0)},
                          {options.thresholds.fail, options.thresholds.fail},
                          {}});
      }
      PlotOptions po;
      po.title = "Error over the clip";
      po.x_label = "frame";
      po.y_label = "error (0-1)";
      po.width = 1000;
      po.height = 320;
      po.font_size = 14;
      write_image(line_plot(series, po), (out / "error_plot.png").string());
      plotted = true;
    }
  }

  // The failing frames side by side.
  if (options.video) {
    std::vector<int64_t> failing;
    for (const FrameDiff& f : diff.frames) {
      if (f.status == FrameStatus::compared && f.verdict == Verdict::fail &&
          !f.stats.size_mismatch && static_cast<int>(failing.size()) < kMaxVideoFrames) {
        failing.push_back(f.frame);
      }
    }
    if (!failing.empty()) {
      SideReader re(expected), ra(actual);
      const Image first = re.read(failing.front());
      const int w = first.width, h = first.height;
      VideoOptions vo;
      vo.path = (out / "failing.mp4").string();
      vo.fps = fps_to_rational(options.video_fps);
      vo.crf = 18;
      auto sink = make_video_sink(3 * w, h, vo);
      Image frame(3 * w, h);
      for (int64_t n : failing) {
        const Image ie = n == failing.front() ? first : re.read(n);
        const Image ia = ra.read(n);
        if (ie.width != w || ie.height != h) continue;  // one video, one size
        blit(ie, frame, 0, 0);
        blit(ia, frame, w, 0);
        blit(abs_diff_image(ie, ia, options.diff_scale), frame, 2 * w, 0);
        sink->write(frame, n);
      }
      sink->finish();
      files.video = vo.path;
    }
  }

  // report.json
  json frames = json::array();
  json failed_items = json::array(), passed_items = json::array(), new_items = json::array(),
       deleted_items = json::array(), diff_items = json::array(), expected_items = json::array(),
       actual_items = json::array();
  for (const FrameDiff& f : diff.frames) {
    const std::string name = frame_file(f.frame);
    json j = {{"frame", f.frame},
              {"status", frame_status_name(f.status)},
              {"verdict", verdict_name(f.verdict)},
              {"reason", f.reason},
              {"images", has_images[&f - diff.frames.data()]}};
    if (f.status != FrameStatus::extra) expected_items.push_back(name);
    if (f.status != FrameStatus::missing) actual_items.push_back(name);
    if (f.status == FrameStatus::missing) deleted_items.push_back(name);
    if (f.status == FrameStatus::extra) new_items.push_back(name);
    if (f.status == FrameStatus::compared) {
      const ImageDiffStats& s = f.stats;
      (f.verdict == Verdict::fail ? failed_items : passed_items).push_back(name);
      if (f.verdict != Verdict::pass) diff_items.push_back(name);
      j["size_mismatch"] = s.size_mismatch;
      if (!s.size_mismatch) {
        j["mean_error"] = s.mean_error;
        j["rms_error"] = s.rms_error;
        j["psnr"] = finite_or_null(s.psnr);
        j["max_error"] = s.max_error;
        j["max_pixel"] = {s.max_x, s.max_y};
        j["max_channel"] = std::string(1, kChannel[std::clamp(s.max_channel, 0, 3)]);
        j["fail_pixels"] = s.fail_pixels;
        j["warn_pixels"] = s.warn_pixels;
        j["fail_percent"] = 100.0 * s.fail_share;
        j["ssim"] = s.ssim;
      }
      j["width"] = s.width;
      j["height"] = s.height;
    }
    frames.push_back(j);
  }
  const DiffThresholds& t = options.thresholds;
  json tracks_json = json::array();
  for (const DiffReportTrack& tr : tracks) {
    json ch = json::array();
    for (const auto& c : tr.channels) {
      ch.push_back({{"channel", c.name},
                    {"max_abs", c.max_abs},
                    {"max_frame", c.max_frame},
                    {"first_failing_frame", c.first_failing_frame}});
    }
    tracks_json.push_back({{"name", tr.name},
                           {"verdict", verdict_name(tr.verdict)},
                           {"reason", tr.reason},
                           {"tolerance", tr.tolerance},
                           {"channels", ch}});
  }
  Verdict overall = diff.verdict;
  for (const DiffReportTrack& tr : tracks) overall = std::max(overall, tr.verdict);
  const json report = {{"format", "rigmap-diff"},
                       {"version", 1},
                       {"expected", expected.spec},
                       {"actual", actual.spec},
                       {"verdict", verdict_name(overall)},
                       {"thresholds",
                        {{"fail", t.fail},
                         {"failpercent", t.fail_percent},
                         {"hardfail", finite_or_null(t.hard_fail)},
                         {"allowfailures", t.allow_failures},
                         {"warn", t.warn},
                         {"warnpercent", t.warn_percent},
                         {"hardwarn", finite_or_null(t.hard_warn)}}},
                       {"summary",
                        {{"frames", diff.frames.size()},
                         {"compared", diff.compared},
                         {"passed", diff.passed},
                         {"warned", diff.warned},
                         {"failed", diff.failed},
                         {"missing", diff.missing},
                         {"extra", diff.extra}}},
                       {"worst_frame", files.worst_frame},
                       {"frames", frames},
                       {"tracks", tracks_json},
                       {"expectedItems", expected_items},
                       {"actualItems", actual_items},
                       {"diffItems", diff_items},
                       {"failedItems", failed_items},
                       {"passedItems", passed_items},
                       {"newItems", new_items},
                       {"deletedItems", deleted_items},
                       {"expectedDir", "expected"},
                       {"actualDir", "actual"},
                       {"diffDir", "diff"}};
  files.json = (out / "report.json").string();
  write_text(files.json, report.dump(2) + "\n");

  // report.html
  std::ostringstream h;
  const std::string v = verdict_name(overall);
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>"
    << escape(options.title) << ": " << v << "</title>\n<style>" << kStyle
    << "</style></head>\n<body>\n<h1>" << escape(options.title) << ": <span class=\"" << v << "\">"
    << v << "</span></h1>\n";
  h << "<p>expected <code>" << escape(expected.spec) << "</code>, actual <code>"
    << escape(actual.spec) << "</code></p>\n";
  h << "<p id=\"summary\">" << diff.frames.size() << " frames: " << diff.compared << " compared ("
    << diff.passed << " passed, " << diff.warned << " warned, " << diff.failed << " failed), "
    << diff.missing << " missing from actual, " << diff.extra
    << " only in actual. Thresholds (idiff's): <code>" << escape(thresholds_text(t))
    << "</code>. Images for the " << shown.size()
    << " worst frames that did not pass; every frame's "
    << "figures are in <a href=\"report.json\">report.json</a>."
    << (files.video.empty()
            ? ""
            : " Failing frames side by side: <a href=\"failing.mp4\">failing.mp4</a>.")
    << "</p>\n";
  if (overall != Verdict::pass && !options.rebless_command.empty()) {
    h << "<p class=\"hint\">If the change is intended, accept the actual frames as the new "
         "reference: <code>"
      << escape(options.rebless_command) << "</code></p>\n";
  }
  if (plotted) h << "<p><img id=\"plot\" src=\"error_plot.png\" alt=\"error over the clip\"></p>\n";
  if (!shown.empty()) {
    h << "<p>Heat map scale (largest channel error of a pixel):<br><img id=\"heat-scale\" "
         "src=\"heat_scale.png\" alt=\"heat scale\"></p>\n";
  }
  if (!tracks.empty()) {
    h << "<h2>Parameter tracks</h2>\n<table id=\"tracks\"><thead><tr><th>track</th><th>verdict"
         "</th><th>channel</th><th>max |diff|</th><th>at frame</th><th>first frame over "
         "tolerance</th></tr></thead><tbody>\n";
    for (const DiffReportTrack& tr : tracks) {
      const std::string tv = verdict_name(tr.verdict);
      h << "<tr class=\"" << tv << "\"><td>" << escape(tr.name) << "</td><td class=\"v-" << tv
        << "\">" << tv << (tr.reason.empty() ? "" : ": " + escape(tr.reason))
        << "</td><td colspan=\"4\">tolerance " << num(tr.tolerance) << "</td></tr>\n";
      for (const auto& c : tr.channels) {
        if (c.max_abs <= 0 && c.first_failing_frame < 0) continue;
        h << "<tr><td></td><td></td><td>" << escape(c.name) << "</td><td>" << num(c.max_abs)
          << "</td><td>" << c.max_frame << "</td><td>"
          << (c.first_failing_frame >= 0 ? std::to_string(c.first_failing_frame) : "-")
          << "</td></tr>\n";
      }
    }
    h << "</tbody></table>\n";
  }
  h << "<h2>Frames, worst first</h2>\n<p>Click <em>show expected</em> (or hover over a frame) to "
       "swap actual and expected.</p>\n<table id=\"frames\"><thead><tr><th>frame</th><th>verdict"
       "</th><th>actual / expected</th><th>diff (|a-b| x "
    << num(options.diff_scale) << ")</th><th>heat</th><th>figures</th></tr></thead><tbody>\n";
  for (size_t i : order) {
    const FrameDiff& f = diff.frames[i];
    const std::string fv = verdict_name(f.verdict);
    const std::string name = frame_file(f.frame);
    const bool measured = f.status == FrameStatus::compared && !f.stats.size_mismatch;
    h << "<tr class=\"" << fv << "\" data-frame=\"" << f.frame << "\" data-verdict=\"" << fv
      << "\" data-rms=\"" << (measured ? num(f.stats.rms_error, "%.17g") : "0") << "\"><td>"
      << f.frame << "</td><td class=\"v-" << fv << "\">" << fv
      << (f.status != FrameStatus::compared ? std::string(" (") + frame_status_name(f.status) + ")"
                                            : "")
      << (f.reason.empty() ? "" : ": " + escape(f.reason)) << "</td>";
    if (has_images[i]) {
      h << "<td class=\"swap\" data-showing=\"actual\"><img class=\"frame\" src=\"actual/" << name
        << "\" data-actual=\"actual/" << name << "\" data-expected=\"expected/" << name
        << "\" alt=\"frame " << f.frame << "\"><br><button class=\"toggle\">show expected</button>"
        << "<span class=\"which\">actual</span></td>";
      if (measured) {
        h << "<td><img class=\"diff\" src=\"diff/" << name << "\" alt=\"diff\"></td>"
          << "<td><img class=\"heat\" src=\"heat/" << name << "\" alt=\"heat\"></td>";
      } else {
        h << "<td></td><td></td>";
      }
    } else {
      h << "<td></td><td></td><td></td>";
    }
    h << "<td class=\"fig\">"
      << escape(f.status == FrameStatus::compared ? figures_text(f.stats) : f.reason)
      << "</td></tr>\n";
  }
  h << "</tbody></table>\n<script>" << kScript << "</script>\n</body></html>\n";
  files.html = (out / "report.html").string();
  write_text(files.html, h.str());
  return files;
}

}  // namespace render
