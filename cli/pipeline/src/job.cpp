#include "pipeline/job.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "pipeline/global.h"
#include "sequence/error.h"
#include "sequence/handedness.h"

namespace pipeline {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Reads `key` of `obj` into `out` when present; wrong types become a problem, not an exception.
template <typename T>
void get(const json& obj, const char* key, T& out, const std::string& where,
         std::vector<std::string>& problems) {
  if (!obj.contains(key)) return;
  try {
    // nlohmann converts 1.5 to 1 without a word: an integer key takes integers only.
    if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
      if (!obj.at(key).is_number_integer()) throw json::type_error::create(302, "", nullptr);
    }
    out = obj.at(key).get<T>();
  } catch (const json::exception&) {
    problems.push_back(where + key + ": expected " +
                       (std::is_same_v<T, std::string> ? "a string"
                        : std::is_same_v<T, bool>      ? "true or false"
                        : std::is_integral_v<T>        ? "an integer"
                        : std::is_floating_point_v<T>  ? "a number"
                                                       : "a list of strings") +
                       ", found " + obj.at(key).dump());
  }
}

// The keys of one object of a job, each named once: read() reads a key and knows it, also() knows
// keys read elsewhere; done() reports the unknown keys, then the values of the wrong type.
class Fields {
 public:
  Fields(const json& object, std::string where, std::vector<std::string>& problems)
      : object_(object), where_(std::move(where)), problems_(problems) {}
  template <typename T>
  Fields& read(const char* key, T& out) {
    known_.push_back(key);
    get(object_, key, out, where_, found_);
    return *this;
  }
  Fields& also(std::initializer_list<const char*> keys) {
    known_.insert(known_.end(), keys);
    return *this;
  }
  void done() {
    check_known_keys(object_, where_, known_, problems_);
    problems_.insert(problems_.end(), found_.begin(), found_.end());
  }

 private:
  const json& object_;
  std::string where_;
  std::vector<std::string>& problems_;
  std::vector<const char*> known_;
  std::vector<std::string> found_;
};

// source.fps, .scale, .min_confidence, .face (docs/jobs.md).
void read_source_options(const json& source, retarget::ReadOptions& read,
                         std::vector<std::string>& problems) {
  check_known_keys(source, "source.",
                   {"sequence", "rig", "video", "fps", "scale", "audio", "audio_offset",
                    "min_confidence", "face", "mirror", "swap", "neutral"},
                   problems);
  auto number = [&](const char* key, double low, double high, const char* expected, double& out) {
    if (!source.contains(key)) return;
    const json& v = source[key];
    if (v.is_number() && v.get<double>() >= low && v.get<double>() <= high) {
      out = v.get<double>();
    } else {
      problems.push_back(std::string("source.") + key + ": expected " + expected + ", found " +
                         v.dump());
    }
  };
  number("fps", 1e-6, 1e6, "a frame rate above 0", read.fps);
  number("min_confidence", 0.0, 1.0, "a confidence in 0..1", read.min_confidence);
  if (source.contains("scale")) {
    const json& v = source["scale"];
    try {
      read.scale = retarget::parse_scale(v.is_string() ? v.get<std::string>() : v.dump(), "");
    } catch (const retarget::InputError&) {
      problems.push_back("source.scale: expected \"auto\" or a factor above 0, found " + v.dump());
    }
  }
  if (source.contains("mirror")) {
    if (source["mirror"].is_boolean()) {
      read.mirror = source["mirror"].get<bool>();
    } else {
      problems.push_back("source.mirror: expected true or false, found " + source["mirror"].dump());
    }
  }
  if (source.contains("swap")) {
    const json& v = source["swap"];
    bool ok = v.is_array();
    for (size_t i = 0; ok && i < v.size(); ++i) {
      const std::string where = "source.swap[" + std::to_string(i) + "]";
      if (!v[i].is_string()) {
        problems.push_back(where + ": expected \"A,B\" (two channel names), found " + v[i].dump());
        continue;
      }
      try {
        read.swap.push_back(retarget::parse_channel_swap(v[i].get<std::string>(), where));
      } catch (const retarget::InputError& e) {
        problems.push_back(where + ": expected \"A,B\" (two different channel names), found " +
                           v[i].dump());
      }
    }
    if (!ok) {
      problems.push_back("source.swap: expected a list of \"A,B\" channel pairs, found " +
                         v.dump());
    }
  }
  if (source.contains("face")) {
    const json& v = source["face"];
    if (v.is_number_integer() && v.get<long long>() >= 0) {
      read.face = v.get<long long>();
    } else {
      problems.push_back("source.face: expected a face_id (an integer >= 0), found " + v.dump());
    }
  }
}

// source.neutral: "auto" or a frame number (retarget/neutral.h).
void read_neutral(const json& v, retarget::NeutralSpec& neutral,
                  std::vector<std::string>& problems) {
  try {
    if (v.is_string()) {
      neutral = retarget::parse_neutral(v.get<std::string>(), "source.neutral");
      return;
    }
    if (v.is_number_integer()) {
      neutral = retarget::parse_neutral(v.dump(), "source.neutral");
      return;
    }
  } catch (const retarget::InputError&) {  // a negative frame: the problem below
  }
  problems.push_back(
      "source.neutral: expected \"auto\" or a frame number (an integer >= 0), found " + v.dump());
}

}  // namespace

void check_known_keys(const json& object, const std::string& where,
                      const std::vector<const char*>& known, std::vector<std::string>& problems) {
  if (!object.is_object()) return;
  for (auto it = object.begin(); it != object.end(); ++it) {
    bool ok = false;
    for (const char* k : known) ok = ok || it.key() == k;
    if (!ok) problems.push_back(where + it.key() + ": unknown key");
  }
}

std::string resolve(const JobSpec& job, const std::string& path) {
  if (path.empty() || is_builtin_spec(path) || fs::path(path).is_absolute()) return path;
  return (fs::path(job.base_dir.empty() ? "." : job.base_dir) / path).lexically_normal().string();
}

json JobSpec::to_json() const {
  json j;
  j["version"] = 1;
  json source = {{"sequence", this->source}};
  if (!source_rig.empty()) source["rig"] = source_rig;
  if (!source_video.empty()) source["video"] = source_video;
  if (!audio.empty()) source["audio"] = audio;
  if (has_audio_offset) source["audio_offset"] = audio_offset;
  const retarget::ReadOptions defaults = default_source_read();
  if (source_read.fps > 0) source["fps"] = source_read.fps;
  if (source_read.scale != defaults.scale) source["scale"] = source_read.scale;
  if (source_read.min_confidence != defaults.min_confidence) {
    source["min_confidence"] = source_read.min_confidence;
  }
  if (source_read.face >= 0) source["face"] = source_read.face;
  if (source_read.mirror) source["mirror"] = true;
  if (!source_read.swap.empty()) {
    json pairs = json::array();
    for (const auto& [a, b] : source_read.swap) pairs.push_back(a + "," + b);
    source["swap"] = pairs;
  }
  if (neutral.kind == retarget::NeutralSpec::Kind::kAuto) source["neutral"] = "auto";
  if (neutral.kind == retarget::NeutralSpec::Kind::kFrame) source["neutral"] = neutral.frame;
  j["source"] = source;
  if (!data_root.empty()) j["data_root"] = data_root;
  j["character"] = character;
  if (suggest_examples > 0) {
    j["examples"] = {{"suggest", suggest_examples}, {"artist", artist}};
  } else {
    j["examples"] = {{"file", examples}};
  }
  json methods_json = json::array();
  for (const auto& m : methods) {
    json mj = {{"name", m.name}, {"caption", m.caption}};
    if (!m.options.is_null() && !m.options.empty()) mj["options"] = m.options;
    if (!m.adjust.is_null()) mj["adjust"] = m.adjust;
    if (!m.mapping.empty()) mj["mapping"] = m.mapping;
    if (!m.prior.empty()) mj["prior"] = m.prior;
    methods_json.push_back(mj);
  }
  j["methods"] = methods_json;
  j["outputs"] = {{"video", video},
                  {"frames", frames_dir},
                  {"sheet", sheet},
                  {"tracks", tracks_dir},
                  {"models", models_dir}};
  if (!gltf_dir.empty()) j["outputs"]["gltf"] = gltf_dir;
  j["render"] = {{"size", {width, height}},
                 {"view", view},
                 {"look", look},
                 {"plot", plot},
                 {"crf", crf},
                 {"preset", preset},
                 {"sheet_frames", sheet_frames},
                 {"png_compression", png_compression},
                 {"gl", gl}};
  if (codec != "h264") j["render"]["codec"] = codec;
  if (!frames.empty()) j["render"]["frames"] = frames;
  if (!truth.empty()) j["render"]["truth"] = truth;
  if (error_max_mm > 0.0) j["render"]["error_max_mm"] = error_max_mm;
  review_keys_to_json(*this, j);
  if (!check.is_null()) j["check"] = check;
  return j;
}

JobSpec read_job(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw UsageError(path + ": the job file does not exist");
  if (fs::is_directory(path, ec)) throw UsageError(path + ": is a directory, not a job file");
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  json j;
  try {
    j = json::parse(text.str());
  } catch (const json::parse_error& e) {
    throw UsageError(path + ": not valid JSON: " + e.what());
  } catch (const json::exception& e) {  // e.g. out_of_range.406: a number too large for a double
    throw UsageError(path + ": not valid JSON: " + e.what());
  }
  if (!j.is_object()) throw UsageError(path + ": expected a JSON object at the top");

  JobSpec job;
  job.path = path;
  job.base_dir = fs::path(path).parent_path().string();
  std::vector<std::string> problems;
  check_known_keys(j, "",
                   {"$schema", "version", "source", "data_root", "character", "examples", "methods",
                    "outputs", "render", "check"},
                   problems);
  get(j, "data_root", job.data_root, "", problems);
  if (!job.data_root.empty()) job.data_root = resolve(job, job.data_root);
  get(j, "character", job.character, "", problems);
  if (j.contains("source")) {
    const json& s = j["source"];
    if (s.is_string()) {
      job.source = s.get<std::string>();
    } else if (s.is_object()) {
      get(s, "sequence", job.source, "source.", problems);
      get(s, "rig", job.source_rig, "source.", problems);
      get(s, "video", job.source_video, "source.", problems);
      get(s, "audio", job.audio, "source.", problems);
      job.has_audio_offset = s.contains("audio_offset");
      get(s, "audio_offset", job.audio_offset, "source.", problems);
      read_source_options(s, job.source_read, problems);
      if (s.contains("neutral")) read_neutral(s["neutral"], job.neutral, problems);
    } else {
      problems.push_back("source: expected a path or {\"sequence\": ..., \"rig\": ...}");
    }
  }
  if (j.contains("examples")) {
    const json& e = j["examples"];
    if (e.is_string()) {
      job.examples = e.get<std::string>();
    } else if (e.is_object()) {
      Fields(e, "examples.", problems)
          .read("file", job.examples)
          .read("suggest", job.suggest_examples)
          .read("artist", job.artist)
          .done();
    } else {
      problems.push_back("examples: expected a path or {\"suggest\": N, \"artist\": ...}");
    }
  }
  if (j.contains("methods")) {
    if (!j["methods"].is_array()) {
      problems.push_back("methods: expected a list");
    } else {
      for (size_t i = 0; i < j["methods"].size(); ++i) {
        const json& m = j["methods"][i];
        JobMethod method;
        const std::string where = "methods[" + std::to_string(i) + "].";
        if (m.is_string()) {
          method.name = m.get<std::string>();
        } else if (m.is_object()) {
          check_known_keys(m, where, {"name", "caption", "options", "adjust", "mapping", "prior"},
                           problems);
          get(m, "name", method.name, where, problems);
          get(m, "caption", method.caption, where, problems);
          get(m, "mapping", method.mapping, where, problems);
          get(m, "prior", method.prior, where, problems);
          if (m.contains("options")) method.options = m["options"];
          if (m.contains("adjust")) method.adjust = m["adjust"];
        } else {
          problems.push_back(where + ": expected a method name or an object");
        }
        if (method.caption.empty()) method.caption = method.name;
        job.methods.push_back(method);
      }
    }
  }
  if (j.contains("outputs")) {
    const json& o = j["outputs"];
    if (!o.is_object()) problems.push_back("outputs: expected an object, found " + o.dump());
    Fields(o, "outputs.", problems)
        .read("video", job.video)
        .read("frames", job.frames_dir)
        .read("sheet", job.sheet)
        .read("tracks", job.tracks_dir)
        .read("models", job.models_dir)
        .read("gltf", job.gltf_dir)
        .also({"figure"})  // read_review_keys
        .done();
  }
  read_review_keys(j.value("render", json()), j.value("outputs", json()), job, problems);
  if (j.contains("render")) {
    const json& r = j["render"];
    if (!r.is_object()) problems.push_back("render: expected an object, found " + r.dump());
    Fields(r, "render.", problems)
        .read("view", job.view)
        .read("look", job.look)
        .read("plot", job.plot)
        .read("codec", job.codec)
        .read("crf", job.crf)
        .read("preset", job.preset)
        .read("sheet_frames", job.sheet_frames)
        .read("png_compression", job.png_compression)
        .read("gl", job.gl)
        .read("frames", job.frames)
        .read("truth", job.truth)
        .read("error_max_mm", job.error_max_mm)
        .also({"size", "slate", "burnins"})  // below; read_review_keys
        .done();
    if (r.contains("size")) {
      const json& size = r["size"];
      if (size.is_array() && size.size() == 2 && size[0].is_number_integer() &&
          size[1].is_number_integer()) {
        job.width = size[0].get<int>();
        job.height = size[1].get<int>();
      } else {
        problems.push_back("render.size: expected [width, height], found " + size.dump());
      }
    }
  }
  if (j.contains("check")) job.check = j["check"];
  collect_job_problems(job, problems);  // every problem, structural or not, listed at once
  if (!problems.empty()) throw_job_problems(job, problems);
  return job;
}

}  // namespace pipeline
