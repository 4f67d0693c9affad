// Method auto through the model JSON and the command line: the saved model round-trips, `apply`
// reproduces `retarget`'s output bit for bit, and examples files come in any frame order.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_test_util.h"
#include "retarget/auto_method.h"
#include "retarget/model_io.h"
#include "retarget/suggest.h"
#include "rig/builtin_performance.h"
#include "sequence/error.h"
#include "sequence/sequence_io.h"

namespace fs = std::filesystem;

using cli_test::slurp;

namespace {

fs::path dir() {
  fs::path p = fs::path(RIGMAP_TEST_OUTPUT) / "cli_auto" /
               ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::vector<int> lines_as_ints(const std::string& text) {
  std::vector<int> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && std::isdigit(static_cast<unsigned char>(line[0])))
      out.push_back(std::stoi(line));
  }
  return out;
}

}  // namespace

TEST(CliAuto, ModelJsonRoundTripsAndAppliesTheSameBits) {
  const retarget::Sequence perf = rig::builtin_performance();
  const std::vector<int> rows = retarget::suggest_frames(perf.values, 10, {});
  const Eigen::MatrixXd T = rig::builtin_artist_pose(perf).values;
  Eigen::MatrixXd Y(10, T.cols());
  for (int i = 0; i < 10; ++i) Y.row(i) = T.row(rows[static_cast<size_t>(i)]);
  retarget::Model m = retarget::fit_auto(perf.values, rows, Y);
  m.input_channels = perf.channels;
  ASSERT_TRUE(m.is_auto());
  const std::string text = retarget::model_to_json_text(m);
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j.at("method"), "auto");
  EXPECT_EQ(j.at("version"), 2);
  const retarget::Model back = retarget::model_from_json_text(text, "m.json");
  ASSERT_TRUE(back.is_auto());
  EXPECT_EQ(back.part_labels, m.part_labels);
  EXPECT_EQ(back.part_outputs, m.part_outputs);
  EXPECT_TRUE(back.apply(perf.values) == m.apply(perf.values));
  EXPECT_EQ(retarget::model_to_json_text(back), text);
  // A part naming an output twice is refused, naming the key.
  nlohmann::json bad = j;
  bad["parts"][0]["outputs"].push_back(bad["parts"][0]["outputs"][0]);
  EXPECT_THROW(retarget::model_from_json_text(bad.dump(), "m.json"), retarget::InputError);
}

TEST(CliAuto, DefaultRetargetIsAutoApplyMatchesAndExamplesInSuggestOrder) {
  const fs::path d = dir();
  retarget::write_sequence(rig::builtin_performance(), (d / "take.csv").string());
  // The frames in the order suggest prints them (most useful first), posed by the built-in
  // artist, written in that order.
  cli_test::RunResult r = cli_test::rigmap("suggest -k 8 --source " + (d / "take.csv").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::vector<int> frames = lines_as_ints(r.output);
  ASSERT_EQ(frames.size(), 8u);
  ASSERT_FALSE(std::is_sorted(frames.begin(), frames.end())) << "the test needs an unsorted order";
  const retarget::Sequence perf = rig::builtin_performance();
  const retarget::Sequence posed = rig::builtin_artist_pose(perf, frames);  // sorted
  {
    std::ofstream ex(d / "ex.csv");
    ex << "frame";
    for (const auto& c : posed.channels) ex << "," << c;
    ex << "\n";
    for (int f : frames) {
      const int row = posed.row_of_frame(f);
      ex << f;
      for (int c = 0; c < posed.num_channels(); ++c) ex << "," << posed.values(row, c);
      ex << "\n";
    }
  }
  r = cli_test::rigmap("retarget --source " + (d / "take.csv").string() + " --examples " +
                       (d / "ex.csv").string() + " -o " + (d / "fit.csv").string() +
                       " --model-out " + (d / "model.json").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("method: auto"), std::string::npos) << r.output;
  r = cli_test::rigmap("apply --model " + (d / "model.json").string() + " --source " +
                       (d / "take.csv").string() + " -o " + (d / "applied.csv").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(slurp(d / "fit.csv"), slurp(d / "applied.csv"));
  // A repeated frame is still an error (exit 2) naming both lines.
  std::string text = slurp(d / "ex.csv");
  const std::string second_line =
      text.substr(text.find('\n') + 1, text.find('\n', text.find('\n') + 1) - text.find('\n'));
  std::ofstream(d / "dup.csv") << text << second_line;
  r = cli_test::rigmap("retarget --source " + (d / "take.csv").string() + " --examples " +
                       (d / "dup.csv").string() + " -o " + (d / "dup_fit.csv").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("dup.csv:10:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("also on line 2"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "dup_fit.csv"));
}

TEST(CliAuto, RigRangesClampAndThePriorRoundTrip) {
  const fs::path d = dir();
  const retarget::Sequence perf = rig::builtin_performance();
  retarget::write_sequence(perf, (d / "take.csv").string());
  // Examples posed on builtin:character (controls smile -1..1, brows -1..1, the others 0..1).
  const std::vector<int> rows = retarget::suggest_frames(perf.values, 8, {});
  retarget::write_sequence(rig::builtin_artist_pose(perf, rows), (d / "ex.csv").string());
  cli_test::RunResult r =
      cli_test::rigmap("retarget --source " + (d / "take.csv").string() + " --examples " +
                       (d / "ex.csv").string() + " --rig builtin:character -o " +
                       (d / "fit.csv").string() + " --model-out " + (d / "model.json").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("to the rig's control ranges (8 of 8 channels"), std::string::npos)
      << r.output;
  const nlohmann::json j = nlohmann::json::parse(slurp(d / "model.json"));
  const retarget::Sequence ex = retarget::read_sequence((d / "ex.csv").string());
  ASSERT_EQ(j.at("output_lower").size(), ex.channels.size());
  for (size_t c = 0; c < ex.channels.size(); ++c) {
    const bool two_sided = ex.channels[c] == "smile" || ex.channels[c] == "brows" ||
                           ex.channels[c].rfind("eyes_", 0) == 0;
    EXPECT_GE(j.at("output_lower")[c].get<double>(), two_sided ? -1.0 : 0.0) << ex.channels[c];
    EXPECT_LE(j.at("output_upper")[c].get<double>(), 1.0) << ex.channels[c];
  }
  r = cli_test::rigmap("apply --model " + (d / "model.json").string() + " --source " +
                       (d / "take.csv").string() + " -o " + (d / "applied.csv").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(slurp(d / "fit.csv"), slurp(d / "applied.csv"));
  // --rig is for auto (and mapping) only.
  r = cli_test::rigmap("retarget --source " + (d / "take.csv").string() + " --examples " +
                       (d / "ex.csv").string() + " --rig builtin:character --method " +
                       "rls-none-linear -o " + (d / "ridge.csv").string());
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("--rig is used by --method auto and mapping only"), std::string::npos)
      << r.output;

  // A prior part (outputs named like source channels) and the rig's clamps round-trip through
  // the model JSON and apply to the same bits.
  Eigen::MatrixXd Y(8, 2);
  const long jaw =
      std::find(perf.channels.begin(), perf.channels.end(), "jawOpen") - perf.channels.begin();
  for (int i = 0; i < 8; ++i) {
    Y(i, 0) = perf.values(rows[static_cast<size_t>(i)], jaw);
    Y(i, 1) = 0.3 * perf.values(rows[static_cast<size_t>(i)], 0);
  }
  retarget::AutoOptions o;
  o.output_names = {"JawOpen", "mouth_open"};
  o.rig_min = {0.0, 0.0};
  o.rig_max = {0.9, 1.0};
  std::vector<retarget::AutoChoice> choices;
  retarget::Model m = retarget::fit_auto(perf.values, rows, Y, {}, o, &choices, perf.channels);
  m.input_channels = perf.channels;
  ASSERT_EQ(choices[0].candidate, "prior: the source channel of the same name");
  const std::string text = retarget::model_to_json_text(m);
  const retarget::Model back = retarget::model_from_json_text(text, "m.json");
  EXPECT_EQ(back.part_labels, m.part_labels);
  EXPECT_TRUE(back.apply(perf.values) == m.apply(perf.values));
  EXPECT_LE(back.apply(perf.values).col(0).maxCoeff(), 0.9);
  EXPECT_EQ(retarget::model_to_json_text(back), text);
}
