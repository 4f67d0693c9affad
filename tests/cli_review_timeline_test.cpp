// The review sidecar (review.json) a job's run and a farm run's encode write beside their
// outputs, field by field, and `rigmap timeline`'s OpenTimelineIO timeline of several jobs: its
// structure against the OTIO schema's names, its clips in shot order, every media path
// resolving; bad input named, exit 2.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "cli_test_util.h"
#include "render/image_io.h"
#include "render/timeline.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using cli_test::rigmap;
using cli_test::slurp;

fs::path test_dir() {
  const fs::path dir = fs::path(RIGMAP_TEST_OUTPUT) / "review_timeline" /
                       ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A small job (the built-in take's frames `frames`, 48-pixel panels, two methods) of shot
// `shot`, into DIR/<shot>.json.
std::string write_job(const fs::path& dir, const std::string& shot, const std::string& frames,
                      bool slate, const std::string& video = "comparison.mp4") {
  json review = {{"shot", shot}, {"version", "v003"}};
  json job = {{"source", {{"sequence", "builtin:performance"}, {"rig", "builtin:actor"}}},
              {"character", "builtin:character"},
              {"examples", {{"suggest", 6}, {"artist", "builtin:artist"}}},
              {"methods", {"rls-lle-linear", {{"name", "svr-none-rbf"}, {"caption", "SVR"}}}},
              {"outputs", {{"video", video}}},
              {"render",
               {{"size", {48, 48}}, {"frames", frames}, {"slate", slate ? review : json(false)}}}};
  if (!slate) job["render"]["burnins"] = review;
  const std::string path = (dir / (shot + ".json")).string();
  std::ofstream(path) << job.dump(2);
  return path;
}

json read_json(const fs::path& path) { return json::parse(slurp(path.string())); }

std::set<std::string> keys_of(const json& object) {
  std::set<std::string> keys;
  for (const auto& item : object.items()) keys.insert(item.key());
  return keys;
}

// The file a file:// URL names.
std::string path_of_url(const std::string& url) {
  EXPECT_EQ(url.rfind("file://", 0), 0u) << url;
  std::string path;
  for (size_t i = 7; i < url.size(); ++i) {
    if (url[i] == '%' && i + 2 < url.size()) {
      path += static_cast<char>(std::stoi(url.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      path += url[i];
    }
  }
  return path;
}

long long timecode_frames(const std::string& timecode, double fps) {
  long long frames = -1;
  EXPECT_TRUE(render::parse_timecode(timecode, fps, frames)) << timecode;
  return frames;
}

void expect_range(const json& range, double start, double duration, double rate,
                  const std::string& what) {
  EXPECT_EQ(range.at("OTIO_SCHEMA"), "TimeRange.1") << what;
  EXPECT_EQ(keys_of(range), (std::set<std::string>{"OTIO_SCHEMA", "duration", "start_time"}))
      << what;
  for (const char* key : {"start_time", "duration"}) {
    const json& t = range.at(key);
    EXPECT_EQ(t.at("OTIO_SCHEMA"), "RationalTime.1") << what << "." << key;
    EXPECT_EQ(keys_of(t), (std::set<std::string>{"OTIO_SCHEMA", "rate", "value"})) << what;
    EXPECT_DOUBLE_EQ(t.at("rate").get<double>(), rate) << what << "." << key;
  }
  EXPECT_DOUBLE_EQ(range["start_time"]["value"].get<double>(), start) << what;
  EXPECT_DOUBLE_EQ(range["duration"]["value"].get<double>(), duration) << what;
}

}  // namespace

TEST(ReviewSidecar, AJobsRunWritesItsFields) {
  const fs::path dir = test_dir(), out = dir / "out";
  const std::string job = write_job(dir, "sh010", "5-16", false);
  const cli_test::RunResult r = rigmap("run " + job + " -o " + out.string() + " -q");
  ASSERT_EQ(r.status, 0) << r.output;
  ASSERT_TRUE(fs::exists(out / "review.json"));
  const json s = read_json(out / "review.json");
  EXPECT_EQ(s["format"], "rigmap-review");
  EXPECT_EQ(s["format_version"], 1);
  EXPECT_EQ(s["shot"], "sh010");
  EXPECT_EQ(s["version"], "v003");
  EXPECT_EQ(s["first_frame"], 5);
  EXPECT_EQ(s["last_frame"], 16);
  EXPECT_EQ(s["frame_count"], 12);
  EXPECT_EQ(s["frame_range"], "5-16");
  const double fps = s["fps"].get<double>();
  EXPECT_DOUBLE_EQ(fps, 30.0);
  // Timecode in is the clip's first frame's (the video's tmcd), out its last frame's.
  const std::string in = s["timecode_in"], out_tc = s["timecode_out"];
  EXPECT_EQ(timecode_frames(out_tc, fps) - timecode_frames(in, fps), 11) << in << " " << out_tc;
  int w = 0, h = 0;
  render::read_image_size((out / "frames" / "frame_00005.png").string(), w, h);
  EXPECT_EQ(s["width"], w);
  EXPECT_EQ(s["height"], h);
  EXPECT_GT(w, 48);  // the source panel and two methods
  EXPECT_EQ(s["codec"], "h264");
  EXPECT_EQ(s["container"], "mp4");
  EXPECT_EQ(s["movie"], "comparison.mp4");
  EXPECT_EQ(s["frames"], "frames/frame_%05d.png");
  EXPECT_EQ(s["slate"], false);
  EXPECT_EQ(s["methods"], json::parse(R"([{"name": "rls-lle-linear", "caption": "rls-lle-linear"},
                                          {"name": "svr-none-rbf", "caption": "SVR"}])"));
  EXPECT_EQ(s["source"], "builtin:performance");
  EXPECT_EQ(s["character"], "builtin:character");
  EXPECT_EQ(s["rigmap_version"], RIGMAP_VERSION);

  const json& sg = s["shotgrid"];
  EXPECT_EQ(sg["code"], "sh010_v003");
  EXPECT_EQ(sg["sg_path_to_movie"], fs::absolute(out / "comparison.mp4").generic_string());
  EXPECT_TRUE(fs::is_regular_file(sg["sg_path_to_movie"].get<std::string>()));
  EXPECT_EQ(sg["sg_path_to_frames"],
            fs::absolute(out / "frames" / "frame_%05d.png").generic_string());
  EXPECT_EQ(sg["sg_first_frame"], 5);
  EXPECT_EQ(sg["sg_last_frame"], 16);
  EXPECT_EQ(sg["frame_count"], 12);
  EXPECT_EQ(sg["frame_range"], "5-16");
  EXPECT_DOUBLE_EQ(sg["sg_uploaded_movie_frame_rate"].get<double>(), 30.0);
  EXPECT_EQ(sg["sg_movie_has_slate"], false);
  EXPECT_NE(sg["description"].get<std::string>().find("SVR"), std::string::npos);
  const json& ft = s["ftrack"];
  EXPECT_EQ(ft["component"], "ftrackreview-mp4");
  EXPECT_EQ(
      ft["ftr_meta"],
      json({{"frameIn", 5}, {"frameOut", 16}, {"frameRate", 30.0}, {"width", w}, {"height", h}}));

  // The manifest lists it among the outputs.
  const json manifest = read_json(out / "manifest.json");
  bool listed = false;
  for (const json& o : manifest["outputs"]) listed |= o["path"] == "review.json";
  EXPECT_TRUE(listed);
}

TEST(ReviewSidecar, AFarmRunsEncodeWritesItWithTheMovieItMade) {
  const fs::path dir = test_dir(), out = dir / "out";
  const std::string job = write_job(dir, "sh040", "0-9", false, "review.mov");
  cli_test::RunResult r = rigmap("run " + job + " -o " + out.string() + " -q --stage fit");
  ASSERT_EQ(r.status, 0) << r.output;
  for (int i = 0; i < 2; ++i) {
    r = rigmap("run " + job + " -o " + out.string() + " -q --stage render --shard " +
               std::to_string(i) + "/2");
    ASSERT_EQ(r.status, 0) << r.output;
  }
  EXPECT_FALSE(fs::exists(out / "review.json")) << "a shard's run finishes no clip";
  r = rigmap("encode " + out.string() + " -o " + (out / "review.mov").string() + " -q");
  ASSERT_EQ(r.status, 0) << r.output;
  const json s = read_json(out / "review.json");
  EXPECT_EQ(s["shot"], "sh040");
  EXPECT_EQ(s["version"], "v003");
  EXPECT_EQ(s["frame_range"], "0-9");
  EXPECT_EQ(s["movie"], "review.mov");
  EXPECT_EQ(s["container"], "mov");
  EXPECT_EQ(s["codec"], "h264");
  EXPECT_EQ(s["frames"], "frames/frame_%05d.png");
  int w = 0, h = 0;
  render::read_image_size((out / "frames" / "frame_00000.png").string(), w, h);
  EXPECT_EQ(s["width"], w);
  EXPECT_EQ(s["height"], h);
  EXPECT_EQ(s["methods"].size(), 2u);
}

TEST(Timeline, OneClipPerShotInShotOrderWithEveryMediaPathResolving) {
  const fs::path dir = test_dir();
  // Given out of order; sh020 is headed by a slate.
  const std::vector<std::pair<std::string, bool>> jobs = {
      {"sh020", true}, {"sh010", false}, {"sh9", false}};
  std::vector<std::string> outs;
  for (const auto& [shot, slate] : jobs) {
    const fs::path out = dir / shot;
    const cli_test::RunResult r =
        rigmap("run " + write_job(dir, shot, "0-7", slate) + " -o " + out.string() + " -q");
    ASSERT_EQ(r.status, 0) << r.output;
    outs.push_back(out.string());
  }
  const fs::path otio = dir / "shots.otio";
  const cli_test::RunResult r =
      rigmap("timeline " + outs[0] + " " + outs[1] + " " +
             (fs::path(outs[2]) / "review.json").string() + " -o " + otio.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("wrote " + otio.string() + " (3 shots)"), std::string::npos) << r.output;

  const json t = read_json(otio);
  EXPECT_EQ(t["OTIO_SCHEMA"], "Timeline.1");
  EXPECT_EQ(keys_of(t), (std::set<std::string>{"OTIO_SCHEMA", "metadata", "name",
                                               "global_start_time", "tracks"}));
  EXPECT_EQ(t["name"], "shots");
  EXPECT_TRUE(t["global_start_time"].is_null());
  const std::set<std::string> composition_keys = {"OTIO_SCHEMA",  "metadata", "name",
                                                  "source_range", "effects",  "markers",
                                                  "enabled",      "children"};
  const json& stack = t["tracks"];
  EXPECT_EQ(stack["OTIO_SCHEMA"], "Stack.1");
  EXPECT_EQ(keys_of(stack), composition_keys);
  ASSERT_EQ(stack["children"].size(), 1u);
  const json& track = stack["children"][0];
  EXPECT_EQ(track["OTIO_SCHEMA"], "Track.1");
  std::set<std::string> track_keys = composition_keys;
  track_keys.insert("kind");
  EXPECT_EQ(keys_of(track), track_keys);
  EXPECT_EQ(track["kind"], "Video");
  ASSERT_EQ(track["children"].size(), 3u);

  const std::vector<std::string> order = {"sh9", "sh010", "sh020"};
  for (size_t i = 0; i < order.size(); ++i) {
    const json& clip = track["children"][i];
    const std::string what = "clip " + std::to_string(i);
    EXPECT_EQ(clip["OTIO_SCHEMA"], "Clip.2") << what;
    EXPECT_EQ(keys_of(clip),
              (std::set<std::string>{"OTIO_SCHEMA", "metadata", "name", "source_range", "effects",
                                     "markers", "enabled", "media_references",
                                     "active_media_reference_key"}))
        << what;
    EXPECT_EQ(clip["name"], order[i] + " v003") << what;
    EXPECT_EQ(clip["active_media_reference_key"], "DEFAULT_MEDIA") << what;
    ASSERT_EQ(clip["media_references"].size(), 1u) << what;
    const json& ref = clip["media_references"]["DEFAULT_MEDIA"];
    EXPECT_EQ(ref["OTIO_SCHEMA"], "ExternalReference.1") << what;
    EXPECT_EQ(keys_of(ref),
              (std::set<std::string>{"OTIO_SCHEMA", "metadata", "name", "available_range",
                                     "available_image_bounds", "target_url"}))
        << what;
    // The media resolves: the shot's own movie.
    const fs::path shot_dir = dir / order[i];
    const std::string movie = path_of_url(ref["target_url"]);
    EXPECT_TRUE(fs::is_regular_file(movie)) << movie;
    EXPECT_TRUE(fs::equivalent(movie, shot_dir / "comparison.mp4")) << movie;
    EXPECT_EQ(clip["metadata"]["rigmap"]["review"],
              fs::absolute(shot_dir / "review.json").lexically_normal().generic_string());
    // The available range starts at the movie's first timecode (the slate's, one frame before
    // the clip's first, for sh020); the clip's range is the shot's frames.
    const json s = read_json(shot_dir / "review.json");
    const double fps = s["fps"];
    const double in = static_cast<double>(timecode_frames(s["timecode_in"], fps));
    const bool slate = order[i] == "sh020";
    expect_range(ref["available_range"], in - (slate ? 1 : 0), 8 + (slate ? 1 : 0), fps,
                 what + " available_range");
    expect_range(clip["source_range"], in, 8, fps, what + " source_range");
  }
}

TEST(Timeline, BadInputIsNamedAndExitsTwo) {
  const fs::path dir = test_dir();
  const fs::path otio = dir / "shots.otio";
  fs::create_directories(dir / "empty");
  cli_test::RunResult r = rigmap("timeline " + (dir / "empty").string() + " -o " + otio.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find((dir / "empty" / "review.json").string() + ": missing"),
            std::string::npos)
      << r.output;

  fs::create_directories(dir / "broken");
  std::ofstream((dir / "broken" / "review.json").string()) << "{\"format\": \"rigmap-review\", ";
  r = rigmap("timeline " + (dir / "broken").string() + " -o " + otio.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find((dir / "broken" / "review.json").string() + ": not JSON"),
            std::string::npos)
      << r.output;

  fs::create_directories(dir / "partial");
  std::ofstream((dir / "partial" / "review.json").string())
      << R"({"format": "rigmap-review", "shot": "sh1", "version": ""})";
  r = rigmap("timeline " + (dir / "partial").string() + " -o " + otio.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(
      r.output.find((dir / "partial" / "review.json").string() + ": not a rigmap review sidecar"),
      std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(otio)) << "nothing is written from bad input";
}
