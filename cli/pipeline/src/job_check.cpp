// A job's "check" block: read with the job, run by `rigmap run` after the render stage.
#include <filesystem>

#include "pipeline/diff.h"
#include "pipeline/report.h"

namespace pipeline {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const char* const kCheckKeys[] = {
    "expected", "fail",         "failpercent", "hardfail", "allowfailures", "warn", "warnpercent",
    "hardwarn", "fail_missing", "tolerance",   "images",   "report",        "junit"};

}  // namespace

void collect_check_problems(const JobSpec& job, std::vector<std::string>& problems) {
  if (job.check.is_null()) return;
  const json& c = job.check;
  if (!c.is_object()) {
    problems.push_back("check: expected {\"expected\": PATH, thresholds...}");
    return;
  }
  check_known_keys(c, "check.", {std::begin(kCheckKeys), std::end(kCheckKeys)}, problems);
  if (!c.contains("expected") || !c["expected"].is_string()) {
    problems.push_back(
        "check.expected: missing (the reference frames: a folder, a pattern, a "
        "video or a job's output folder)");
  } else if (!fs::exists(resolve(job, c["expected"].get<std::string>()))) {
    problems.push_back("check.expected '" + resolve(job, c["expected"].get<std::string>()) +
                       "' does not exist (make it once with: rigmap diff REFERENCE OUTPUT "
                       "--update)");
  }
  for (const char* k :
       {"fail", "failpercent", "hardfail", "warn", "warnpercent", "hardwarn", "tolerance"}) {
    if (c.contains(k) && (!c[k].is_number() || c[k].get<double>() < 0)) {
      problems.push_back(std::string("check.") + k + ": expected a number >= 0, found " +
                         c[k].dump());
    }
  }
  for (const char* k : {"allowfailures", "images"}) {
    if (c.contains(k) && (!c[k].is_number_integer() || c[k].get<int64_t>() < 0)) {
      problems.push_back(std::string("check.") + k + ": expected an integer >= 0");
    }
  }
  if (c.contains("fail_missing") && !c["fail_missing"].is_boolean()) {
    problems.push_back("check.fail_missing: expected true or false");
  }
  for (const char* k : {"report", "junit"}) {
    if (c.contains(k) && !c[k].is_string())
      problems.push_back(std::string("check.") + k + ": expected a path");
  }
}

void run_job_check(const JobSpec& job, const std::string& out_dir, const GlobalOptions& global) {
  if (job.check.is_null()) return;
  const json& c = job.check;
  DiffOptions o;
  o.expected = resolve(job, c.at("expected").get<std::string>());
  o.actual = out_dir;
  render::DiffThresholds& t = o.thresholds;
  t.fail = c.value("fail", t.fail);
  t.fail_percent = c.value("failpercent", t.fail_percent);
  t.hard_fail = c.value("hardfail", t.hard_fail);
  t.allow_failures = c.value("allowfailures", t.allow_failures);
  t.warn = c.value("warn", t.warn);
  t.warn_percent = c.value("warnpercent", t.warn_percent);
  t.hard_warn = c.value("hardwarn", t.hard_warn);
  o.fail_missing = c.value("fail_missing", false);
  o.tolerance = c.value("tolerance", o.tolerance);
  o.image_frames = c.value("images", o.image_frames);
  o.report_dir = (fs::path(out_dir) / c.value("report", std::string("diff"))).string();
  if (c.contains("junit")) o.junit = (fs::path(out_dir) / c["junit"].get<std::string>()).string();
  o.rebless = "rigmap diff " + o.expected + " " + out_dir + " --update";
  say_result(global, "check: " + out_dir + " against " + o.expected);
  run_diff(o, global);
}

}  // namespace pipeline
