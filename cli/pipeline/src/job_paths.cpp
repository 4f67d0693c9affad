#include "pipeline/job_paths.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <utility>

#include "pipeline/global.h"
#include "rig/rig_io.h"

namespace pipeline {
namespace fs = std::filesystem;

namespace {

// The path with every symbolic link of its existing part resolved, a dangling one included (the
// rest kept as written).
fs::path real(const fs::path& p, int hops = 0) {
  std::error_code ec;
  const fs::path a = fs::absolute(p, ec).lexically_normal();
  const fs::path parts = a.relative_path();
  fs::path at = a.root_path();
  for (auto it = parts.begin(); it != parts.end(); ++it) {
    at /= *it;
    const fs::file_status st = fs::symlink_status(at, ec);
    if (!fs::exists(st)) {  // the rest does not exist yet
      for (++it; it != parts.end(); ++it) at /= *it;
      return at;
    }
    if (fs::is_symlink(st) && hops < 40) {
      const fs::path target = fs::read_symlink(at, ec);
      if (ec) return a;
      at = real(target.is_absolute() ? target : at.parent_path() / target, hops + 1);
    }
  }
  return at;
}

bool within(const fs::path& p, const fs::path& root) {
  const fs::path rel = p.lexically_relative(root);
  return !rel.empty() && *rel.begin() != "..";
}

// Entries of an existing output folder that are symbolic links leading out of `root` (a rerun
// reads frames and models back through them).
void check_entries(const std::string& key, const fs::path& folder, const fs::path& root,
                   std::vector<std::string>& problems) {
  std::error_code ec;
  int outside = 0;
  std::string first;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    if (!it->is_symlink(ec)) continue;
    const fs::path target = real(it->path());
    if (within(target, root)) continue;
    if (outside++ == 0) first = it->path().filename().string() + "' -> '" + target.string();
  }
  if (outside > 0) {
    problems.push_back(key + ": '" + folder.string() + "' holds " + std::to_string(outside) +
                       " symbolic link" + (outside > 1 ? "s" : "") +
                       " leading out of the output folder ('" + first + "')");
  }
}

// One output of the job: `rel` (as the job names it) must stay inside `root` (the output folder,
// symbolic links resolved). Returns the resolved path, or "" after adding a problem.
fs::path check_output(const std::string& key, const std::string& rel, bool folder,
                      const fs::path& root, std::vector<std::string>& problems) {
  const fs::path p(rel);
  if (p.has_root_name() || p.has_root_directory()) {
    problems.push_back(key + ": '" + rel +
                       "' is an absolute path (an output is a relative path inside the output "
                       "folder)");
    return {};
  }
  std::vector<fs::path> parts;
  for (const fs::path& c : p) {
    if (c == "..") {
      problems.push_back(key + ": '" + rel +
                         "' leaves the output folder through '..' (an output is a relative path "
                         "inside the output folder)");
      return {};
    }
    if (!c.empty() && c != ".") parts.push_back(c);
  }
  fs::path at = root, named;
  for (size_t i = 0; i < parts.size(); ++i) {
    at /= parts[i];
    named /= parts[i];
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(at, ec);
    if (!fs::exists(st)) {  // from here on rigmap creates it
      for (size_t k = i + 1; k < parts.size(); ++k) at /= parts[k];
      return at.lexically_normal();
    }
    if (fs::is_symlink(st)) {
      const fs::path target = real(at);
      if (!within(target, root)) {
        problems.push_back(key + ": '" + rel + "': '" + named.string() +
                           "' is a symbolic link to '" + target.string() +
                           "', outside the output folder");
        return {};
      }
      at = target;
    }
    const bool last = i + 1 == parts.size();
    if ((!last || folder) && !fs::is_directory(at, ec)) {
      problems.push_back(key + ": '" + rel + "': '" + named.string() + "' is a file, not a folder");
      return {};
    }
    if (last && !folder && fs::is_directory(at, ec)) {
      problems.push_back(key + ": '" + rel + "' is a folder (expected a file name)");
      return {};
    }
  }
  if (parts.empty() && !folder) {
    problems.push_back(key + ": '" + rel + "' is the output folder (expected a file name)");
    return {};
  }
  if (folder) check_entries(key, at, root, problems);
  return at;
}

struct NamedOutput {
  std::string key, path;
  bool folder;
};

std::vector<NamedOutput> named_outputs(const JobSpec& job) {
  return {{"outputs.video", job.video, false},
          {"outputs.sheet", job.sheet, false},
          {"outputs.frames", job.frames_dir.empty() ? "frames" : job.frames_dir, true},
          {"outputs.tracks", job.tracks_dir, true},
          {"outputs.models", job.models_dir, true},
          {"outputs.gltf", job.gltf_dir, true},
          {"outputs.figure.png", job.figure.png, false},
          {"outputs.figure.svg", job.figure.svg, false},
          {"outputs.figure.pdf", job.figure.pdf, false},
          {"clip.json", "clip.json", false},
          {"examples.csv", "examples.csv", false}};
}

// Whether a file can be made in `folder` (or in its nearest existing parent, where rigmap would
// create it): a real try, which root's permissions, read-only mounts and /proc answer alike.
void probe_folder(const fs::path& folder, const std::string& what) {
  fs::path at = folder;
  std::error_code ec;
  while (!fs::exists(at, ec) && at.has_relative_path()) at = at.parent_path();
  if (!fs::is_directory(at, ec)) {
    throw StageError(what + " '" + folder.string() + "' cannot be created: '" + at.string() +
                     "' is not a folder");
  }
  const fs::path probe = at / (".rigmap-write-check-" + std::to_string(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    const int e = errno;
    if (e == EEXIST) return;  // a file can be made there: this process's own probe
    throw StageError(what + " '" + folder.string() + "' cannot be " +
                     (at == folder ? "written" : "created in '" + at.string() + "'") + ": " +
                     std::strerror(e));
  }
  ::close(fd);
  ::unlink(probe.c_str());
}

}  // namespace

void collect_output_problems(const JobSpec& job, const std::string& out_dir,
                             std::vector<std::string>& problems) {
  const fs::path root = real(out_dir.empty() ? "." : out_dir);
  for (const NamedOutput& o : named_outputs(job)) {
    if (!o.path.empty()) check_output(o.key, o.path, o.folder, root, problems);
  }
}

void check_job_outputs(const JobSpec& job, const std::string& out_dir, const std::string& stage,
                       const std::vector<std::pair<std::string, std::string>>& extra_folders) {
  std::vector<std::string> problems;
  collect_output_problems(job, out_dir, problems);
  const fs::path root = real(out_dir.empty() ? "." : out_dir);
  std::vector<fs::path> extra;
  for (const auto& [what, name] : extra_folders) {
    extra.push_back(check_output(what, name, true, root, problems));
  }
  if (!problems.empty()) throw_job_problems(job, problems);
  probe_folder(root, "the output folder");
  for (size_t i = 0; i < extra.size(); ++i) probe_folder(extra[i], extra_folders[i].first);
  std::vector<std::string> unused;
  for (const NamedOutput& o : named_outputs(job)) {
    const bool fit =
        o.key == "outputs.tracks" || o.key == "outputs.models" || o.key == "outputs.gltf";
    const bool render = o.key == "outputs.frames" || o.key == "outputs.video" ||
                        o.key == "outputs.sheet" || o.key.rfind("outputs.figure", 0) == 0;
    if (o.path.empty() || !(fit ? stage != "render" : render && stage != "fit")) continue;
    const fs::path p = check_output(o.key, o.path, o.folder, root, unused);
    if (!p.empty()) probe_folder(o.folder ? p : p.parent_path(), o.key + " folder");
  }
}

void collect_input_problems(const JobSpec& job, std::vector<std::string>& problems) {
  if (job.inputs_under.empty()) return;
  std::error_code ec;
  const fs::path root = fs::canonical(job.inputs_under, ec);
  if (ec || !fs::is_directory(root, ec)) {
    problems.push_back("--inputs-under '" + job.inputs_under + "' is not a folder");
    return;
  }
  auto inside = [&](const std::string& key, const std::string& path) {
    const fs::path r = real(path);
    if (within(r, root)) return true;
    const bool through_link = r != fs::absolute(path, ec).lexically_normal();
    problems.push_back(key + " '" + path + "' is outside --inputs-under '" + root.string() + "'" +
                       (through_link ? " (it resolves to '" + r.string() + "')" : ""));
    return false;
  };
  const std::pair<const char*, const std::string*> files[] = {
      {"source.sequence", &job.source}, {"source.video", &job.source_video},
      {"source.audio", &job.audio},     {"examples.file", &job.examples},
      {"render.truth", &job.truth},     {"data_root", &job.data_root}};
  for (const auto& [key, spec] : files) {
    if (!spec->empty() && !is_builtin_spec(*spec)) inside(key, resolve(job, *spec));
  }
  for (size_t i = 0; i < job.methods.size(); ++i) {  // hand-made maps
    const std::string where = "methods[" + std::to_string(i) + "].";
    const JobMethod& m = job.methods[i];
    if (!m.mapping.empty()) inside(where + "mapping", resolve(job, m.mapping));
    if (!m.prior.empty()) inside(where + "prior", resolve(job, m.prior));
  }
  rig::LoadOptions lo;
  lo.data_root = data_root_or_default(job.data_root);  // as the rigs will be read
  const std::pair<const char*, const std::string*> rigs[] = {{"source.rig", &job.source_rig},
                                                             {"character", &job.character}};
  for (const auto& [key, spec] : rigs) {
    if (spec->empty() || is_builtin_spec(*spec)) continue;
    const std::string path = resolve(job, *spec);
    if (!inside(key, path)) continue;  // nothing of it is read
    if (fs::is_directory(path, ec)) {  // an OBJ folder: every OBJ in it
      for (fs::directory_iterator it(path, ec), end; !ec && it != end; it.increment(ec)) {
        std::string ext = it->path().extension().string();
        for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        if (ext == ".obj") inside(key, it->path().string());
      }
    } else if (fs::path(path).extension() == ".json") {
      try {
        for (const auto& [k, mesh] : rig::rig_json_mesh_paths(path, lo))
          inside(std::string(key) + " " + path + ": " + k, mesh);
      } catch (const rigmap::InputError&) {
        // Reported when the rig is read (the file is under the folder, so it may be quoted).
      }
    }
  }
}

std::function<void(const std::string&)> read_guard(const std::string& root) {
  if (root.empty()) return {};
  const fs::path r = real(root);
  return [r](const std::string& path) {
    if (!within(real(path), r)) {
      throw rigmap::InputError(path, "",
                               "outside --inputs-under '" + r.string() + "' (refused, not read)");
    }
  };
}

void check_encode_paths(const std::string& dir, const std::string& frames_dir,
                        const std::string& pattern, const std::string& out_path) {
  std::vector<std::string> problems;
  check_output("frames_dir", frames_dir, true, real(dir), problems);
  if (pattern.find('/') != std::string::npos || pattern == "." || pattern == "..") {
    problems.push_back("pattern: '" + pattern +
                       "' names a folder (expected a file name such as frame_%05d.png)");
  }
  if (!problems.empty()) {
    std::string msg = (fs::path(dir) / "clip.json").string() + ":";
    for (const auto& p : problems) msg += "\n  - " + p;
    throw UsageError(msg);
  }
  probe_folder(real(out_path).parent_path(), "the video's folder");
}

}  // namespace pipeline
