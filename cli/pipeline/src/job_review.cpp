// A job's review and paper keys (docs/jobs.md; docs/rendering.md): render.slate, render.burnins and
// outputs.figure, read and checked with the job's other problems before any work starts.
#include <algorithm>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "pipeline/comparison.h"
#include "pipeline/job.h"
#include "pipeline/stages.h"
#include "render/clip.h"
#include "render/compositor.h"
#include "render/figure.h"
#include "render/timeline.h"

namespace pipeline {
using nlohmann::json;

namespace {

const char* const kCorners[] = {"top_left", "top_right", "bottom_left", "bottom_right"};

// The fields a burn-in may name: review_fields' and the frame's own.
bool known_field(const std::string& name) {
  for (const char* f : {"shot", "version", "date", "notes", "source", "character", "methods",
                        "rigmap", "frame", "timecode"}) {
    if (name == f) return true;
  }
  return false;
}

// A string at `key` of `obj` into `out`; anything else a problem naming `where` + key.
void string_at(const json& obj, const char* key, std::string& out, const std::string& where,
               std::vector<std::string>& problems) {
  if (!obj.contains(key)) return;
  if (obj[key].is_string()) {
    out = obj[key].get<std::string>();
  } else {
    problems.push_back(where + key + ": expected a string, found " + obj[key].dump());
  }
}

// true / false, or an object of the given keys (each a string) whose fields go to job.review.
bool read_switch(const json& render, const char* name, const std::vector<const char*>& keys,
                 JobSpec& job, std::vector<std::string>& problems) {
  if (!render.is_object() || !render.contains(name)) return false;
  const json& v = render[name];
  const std::string where = std::string("render.") + name;
  if (v.is_boolean()) return v.get<bool>();
  if (!v.is_object()) {
    problems.push_back(where + ": expected true, false or an object, found " + v.dump());
    return false;
  }
  check_known_keys(v, where + ".", keys, problems);
  ReviewOptions& r = job.review;
  string_at(v, "shot", r.shot, where + ".", problems);
  string_at(v, "version", r.version, where + ".", problems);
  string_at(v, "date", r.date, where + ".", problems);
  string_at(v, "notes", r.notes, where + ".", problems);
  return true;
}

void read_figure(const json& figure, JobSpec::Figure& out, std::vector<std::string>& problems) {
  const std::string where = "outputs.figure";
  if (figure.is_string()) {  // "NAME.png", "NAME.svg" or "NAME.pdf": NAME.png, .svg and .pdf
    const std::string name = figure.get<std::string>();
    const size_t dot = name.rfind('.');
    const std::string ext = dot == std::string::npos ? "" : name.substr(dot);
    if (ext != ".png" && ext != ".svg" && ext != ".pdf") {
      problems.push_back(where + ": expected a .png, .svg or .pdf file name, found \"" + name +
                         "\"");
      return;
    }
    out.png = name.substr(0, dot) + ".png";
    out.svg = name.substr(0, dot) + ".svg";
    out.pdf = name.substr(0, dot) + ".pdf";
    return;
  }
  if (!figure.is_object()) {
    problems.push_back(where + ": expected a file name or {\"png\": ..., \"svg\": ..., " +
                       "\"pdf\": ..., " + "\"frames\": ...}, found " + figure.dump());
    return;
  }
  check_known_keys(figure, where + ".", {"png", "svg", "pdf", "frames", "title"}, problems);
  string_at(figure, "png", out.png, where + ".", problems);
  string_at(figure, "svg", out.svg, where + ".", problems);
  string_at(figure, "pdf", out.pdf, where + ".", problems);
  string_at(figure, "title", out.title, where + ".", problems);
  auto ends_with = [](const std::string& s, const char* ext) {
    const std::string e = ext;
    return s.size() > e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
  };
  if (!out.png.empty() && !ends_with(out.png, ".png")) {
    problems.push_back(where + ".png: expected a .png file name, found \"" + out.png + "\"");
  }
  if (!out.svg.empty() && !ends_with(out.svg, ".svg")) {
    problems.push_back(where + ".svg: expected a .svg file name, found \"" + out.svg + "\"");
  }
  if (!out.pdf.empty() && !ends_with(out.pdf, ".pdf")) {
    problems.push_back(where + ".pdf: expected a .pdf file name, found \"" + out.pdf + "\"");
  }
  if (!out.enabled()) problems.push_back(where + ": give \"png\", \"svg\", \"pdf\" or several");
  if (figure.contains("frames")) {
    const json& f = figure["frames"];
    const bool count = f.is_number_integer() && f.get<long long>() >= 1 && f.get<long long>() <= 64;
    bool list = f.is_array() && !f.empty() && f.size() <= 64;
    for (const json& n : f.is_array() ? f : json::array()) list = list && n.is_number_integer();
    if (count) {
      out.count = f.get<int>();
    } else if (list) {
      for (const json& n : f) out.frames.push_back(n.get<int64_t>());
    } else {
      problems.push_back(where + ".frames: expected a count (1 to 64) or a list of up to 64 " +
                         "frame numbers, found " + f.dump());
    }
  }
}

// Today's date (UTC), or SOURCE_DATE_EPOCH's when set (reproducible builds' convention).
std::string today() {
  std::time_t t = std::time(nullptr);
  if (const char* epoch = std::getenv("SOURCE_DATE_EPOCH")) t = std::strtoll(epoch, nullptr, 10);
  std::tm utc{};
  gmtime_r(&t, &utc);
  char s[16];
  std::strftime(s, sizeof s, "%Y-%m-%d", &utc);
  return s;
}

}  // namespace

void read_review_keys(const json& render, const json& outputs, JobSpec& job,
                      std::vector<std::string>& problems) {
  job.review.slate =
      read_switch(render, "slate", {"shot", "version", "date", "notes"}, job, problems);
  job.review.burnins = read_switch(
      render, "burnins",
      {"shot", "version", "date", "notes", "top_left", "top_right", "bottom_left", "bottom_right"},
      job, problems);
  if (job.review.burnins && render["burnins"].is_object()) {
    const json& b = render["burnins"];
    for (size_t k = 0; k < 4; ++k) {
      string_at(b, kCorners[k], job.review.corners[k], "render.burnins.", problems);
    }
  }
  for (size_t k = 0; k < 4 && job.review.burnins; ++k) {
    std::vector<std::string> unknown;
    render::expand_fields(job.review.corners[k], {}, &unknown);
    for (const std::string& name : unknown) {
      if (!known_field(name)) {
        problems.push_back(std::string("render.burnins.") + kCorners[k] + ": unknown field {" +
                           name + "} (known: shot, version, date, notes, source, character, " +
                           "methods, rigmap, frame, timecode)");
      }
    }
  }
  if (outputs.is_object() && outputs.contains("figure")) {
    read_figure(outputs["figure"], job.figure, problems);
  }
}

void review_keys_to_json(const JobSpec& job, json& j) {
  const ReviewOptions& r = job.review;
  json fields = json::object();
  if (!r.shot.empty()) fields["shot"] = r.shot;
  if (!r.version.empty()) fields["version"] = r.version;
  if (!r.date.empty()) fields["date"] = r.date;
  if (!r.notes.empty()) fields["notes"] = r.notes;
  if (r.slate) j["render"]["slate"] = fields.empty() ? json(true) : fields;
  if (r.burnins) {
    json b = r.slate ? json::object() : fields;
    for (size_t k = 0; k < 4; ++k) b[kCorners[k]] = r.corners[k];
    j["render"]["burnins"] = b;
  }
  if (job.figure.enabled()) {
    json f = json::object();
    if (!job.figure.png.empty()) f["png"] = job.figure.png;
    if (!job.figure.svg.empty()) f["svg"] = job.figure.svg;
    if (!job.figure.pdf.empty()) f["pdf"] = job.figure.pdf;
    if (!job.figure.frames.empty()) {
      f["frames"] = job.figure.frames;
    } else {
      f["frames"] = job.figure.count;
    }
    if (!job.figure.title.empty()) f["title"] = job.figure.title;
    j["outputs"]["figure"] = f;
  }
}

ReviewSubject review_subject(const JobSpec& job) {
  ReviewSubject subject;
  if (!job.path.empty()) {
    const std::string name = job.path.substr(job.path.find_last_of('/') + 1);
    subject.shot = name.substr(0, name.rfind('.'));
  }
  subject.source = job.source;
  subject.character = job.character;
  for (const JobMethod& m : job.methods) subject.methods.push_back(m.caption);
  return subject;
}

std::vector<std::pair<std::string, std::string>> review_fields(const ReviewOptions& review,
                                                               const ReviewSubject& subject) {
  const std::string shot = review.shot.empty() ? subject.shot : review.shot;
  std::string methods;
  for (const std::string& caption : subject.methods)
    methods += (methods.empty() ? "" : ", ") + caption;
  return {{"shot", shot.empty() ? "rigmap" : shot},
          {"version", review.version},
          {"date", review.date.empty() ? today() : review.date},
          {"source", subject.source},
          {"character", subject.character},
          {"methods", methods},
          {"notes", review.notes},
          {"rigmap", RIGMAP_VERSION}};
}

void apply_review(const ReviewOptions& review, const ReviewSubject& subject,
                  render::ClipOptions& options) {
  if (!review.burnins && !review.slate) return;
  const auto fields = review_fields(review, subject);
  if (review.burnins) {
    for (const auto& [name, value] : fields) options.burnins.fields[name] = value;
    options.burnins.top_left = review.corners[0];
    options.burnins.top_right = review.corners[1];
    options.burnins.bottom_left = review.corners[2];
    options.burnins.bottom_right = review.corners[3];
  }
  if (review.slate) options.slate.fields = fields;
}

void write_job_figure(const JobSpec& job, render::ClipRenderer& clip, const std::vector<int>& rows,
                      const std::string& out_dir, Manifest& manifest) {
  if (!job.figure.enabled() || rows.empty()) return;
  std::vector<int> chosen;
  if (job.figure.frames.empty()) {
    chosen = render::spread_rows(rows, job.figure.count);
  } else {
    const auto& frames = clip.timeline().frames;
    std::string missing;
    for (int64_t frame : job.figure.frames) {
      const auto at = std::find_if(rows.begin(), rows.end(),
                                   [&](int r) { return frames[static_cast<size_t>(r)] == frame; });
      if (at == rows.end()) {
        missing += (missing.empty() ? "" : ", ") + std::to_string(frame);
      } else {
        chosen.push_back(*at);
      }
    }
    if (!missing.empty()) {
      throw UsageError("outputs.figure.frames: " + missing +
                       (missing.find(',') != std::string::npos ? " are" : " is") +
                       " not among the clip's frames (" + std::to_string(frames[rows.front()]) +
                       " to " + std::to_string(frames[rows.back()]) + ")");
    }
  }
  const render::FigureGrid grid = render::clip_figure(clip, chosen);
  render::FigureOptions options;
  options.title = job.figure.title;
  const std::filesystem::path base(out_dir);
  const std::string png = job.figure.png.empty() ? "" : (base / job.figure.png).string();
  const std::string svg = job.figure.svg.empty() ? "" : (base / job.figure.svg).string();
  const std::string pdf = job.figure.pdf.empty() ? "" : (base / job.figure.pdf).string();
  for (const std::string& path : {png, svg, pdf}) {
    const auto parent = std::filesystem::path(path).parent_path();
    if (!path.empty() && !parent.empty()) std::filesystem::create_directories(parent);
  }
  render::write_figure(grid, options, png, svg, pdf);
  for (const std::string& path : {png, svg, pdf}) {
    if (!path.empty()) manifest.add_output(path, out_dir);
  }
}

}  // namespace pipeline
