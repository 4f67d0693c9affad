// The model file (retarget/model_io.h): save -> load without cli/, the notes beside the model,
// and the errors a bad file gives.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "retarget/model.h"
#include "retarget/model_io.h"
#include "retarget/tracks.h"
#include "sequence/error.h"

namespace {

namespace fs = std::filesystem;

Eigen::MatrixXd smooth_take(int frames) {
  Eigen::MatrixXd X(frames, 3);
  for (int i = 0; i < frames; ++i) {
    const double t = 5.0 * i / frames;
    X(i, 0) = std::sin(t);
    X(i, 1) = std::cos(1.7 * t);
    X(i, 2) = 0.2 * t;
  }
  return X;
}

retarget::Model fitted_model(retarget::KernelType kernel) {
  const Eigen::MatrixXd X = smooth_take(60);
  const std::vector<int> labelled = {0, 12, 25, 37, 50, 59};
  Eigen::MatrixXd Y(static_cast<long>(labelled.size()), 2);
  for (size_t i = 0; i < labelled.size(); ++i) {
    Y(static_cast<long>(i), 0) = X(labelled[i], 0) * X(labelled[i], 1);
    Y(static_cast<long>(i), 1) = X(labelled[i], 2) + 0.5;
  }
  retarget::MethodOptions options;
  options.kernel = kernel;
  options.landmarks = 20;
  retarget::Model model = retarget::fit(X, labelled, Y, options);
  model.input_channels = {"a", "b", "c"};
  model.output_channels = {"p", "q"};
  return model;
}

std::string scratch(const std::string& name) {
  const fs::path dir = fs::path(RIGMAP_TEST_OUTPUT) / "retarget_model_io";
  fs::create_directories(dir);
  return (dir / name).string();
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(ModelFile, SaveThenLoadGivesTheSameModelAndTheSameBytes) {
  for (const auto kernel : {retarget::KernelType::kRbf, retarget::KernelType::kLinear}) {
    const retarget::Model model = fitted_model(kernel);
    const std::string path = scratch("model.json");
    retarget::save_model(model, path);
    const retarget::Model loaded = retarget::load_model(path);
    EXPECT_EQ(loaded.options.kernel, kernel);
    EXPECT_EQ(loaded.options.gamma, model.options.gamma);
    EXPECT_EQ(loaded.input_channels, model.input_channels);
    EXPECT_EQ(loaded.output_channels, model.output_channels);
    EXPECT_TRUE(loaded.landmarks == model.landmarks);
    EXPECT_TRUE(loaded.weights == model.weights);
    EXPECT_TRUE(loaded.bias == model.bias);
    EXPECT_TRUE(loaded.input_mean == model.input_mean);
    EXPECT_TRUE(loaded.input_std == model.input_std);
    EXPECT_EQ(loaded.fit_frames, model.fit_frames);
    EXPECT_EQ(loaded.num_labels, model.num_labels);
    EXPECT_EQ(loaded.feature_rank, model.feature_rank);
    // The loaded model maps frames to exactly the same numbers.
    const Eigen::MatrixXd X = smooth_take(60);
    EXPECT_TRUE(loaded.apply(X) == model.apply(X));
    EXPECT_EQ(retarget::model_to_json_text(loaded), read_text(path));
  }
}

TEST(ModelFile, WritesTheCaptionAndTheSelectionBesideTheModel) {
  const retarget::Model model = fitted_model(retarget::KernelType::kRbf);
  retarget::ModelFileNotes notes;
  notes.caption = "ours";
  notes.selection = retarget::SelectionRecord{0.25, 27, {}};
  std::string text = retarget::model_to_json_text(model, notes);
  EXPECT_NE(text.find("\"caption\": \"ours\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"criterion\": \"loo\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"candidates\": 27"), std::string::npos) << text;
  EXPECT_EQ(text.find("\"alpha\": 0.5"), std::string::npos) << text;
  retarget::MethodOptions chosen = model.options;
  chosen.alpha = 0.5;
  notes.selection->chosen = chosen;
  text = retarget::model_to_json_text(model, notes);
  EXPECT_NE(text.find("\"alpha\": 0.5"), std::string::npos) << text;
  // The notes are not part of the model: it loads the same.
  const retarget::Model loaded = retarget::model_from_json_text(text, "notes.json");
  EXPECT_TRUE(loaded.weights == model.weights);
  EXPECT_EQ(retarget::model_to_json_text(loaded), retarget::model_to_json_text(model));
}

TEST(ModelFile, BadFilesNameTheFileAndTheKey) {
  const std::string good = retarget::model_to_json_text(fitted_model(retarget::KernelType::kRbf));
  auto message = [](const std::string& text) {
    try {
      retarget::model_from_json_text(text, "m.json");
    } catch (const retarget::InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(message("{\n \"format\": ,\n}").find("m.json:2:"), std::string::npos);
  std::string wrong = good;
  wrong.replace(wrong.find("\"rigmap-model\""), 14, "\"other\"");
  EXPECT_NE(message(wrong).find("key 'format'"), std::string::npos) << message(wrong);
  std::string missing = good;
  missing.replace(missing.find("\"bias\""), 6, "\"bais\"");
  EXPECT_NE(message(missing).find("m.json: key 'bias': found nothing"), std::string::npos)
      << message(missing);
  EXPECT_THROW(retarget::load_model(scratch("absent.json")), retarget::InputError);
}

TEST(ModelFile, ALoadedModelTakesItsInputsByChannelName) {
  const retarget::Model model = fitted_model(retarget::KernelType::kLinear);
  retarget::Sequence take;
  take.channels = {"c", "extra", "a", "b"};
  const Eigen::MatrixXd X = smooth_take(10);
  take.values.resize(10, 4);
  take.values << X.col(2), Eigen::VectorXd::Ones(10), X.col(0), X.col(1);
  EXPECT_TRUE(retarget::model_inputs(model, take, "take.csv") == X);
  take.channels = {"c", "extra", "a", "z"};
  try {
    retarget::model_inputs(model, take, "take.csv");
    ADD_FAILURE() << "a missing channel was accepted";
  } catch (const retarget::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("take.csv: lacks 1 channel(s) the model was fitted on: b"),
              std::string::npos)
        << e.what();
  }
  const retarget::Sequence track = retarget::output_track(take, X.leftCols(2), {"p", "q"});
  EXPECT_EQ(track.channels, (std::vector<std::string>{"p", "q"}));
  EXPECT_EQ(track.num_valid(), 10);
}
