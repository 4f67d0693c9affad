// `rigmap eval` and `rigmap solve` run as a user would (RIGMAP_EXE): a reduced evaluation on the
// built-in faces (2 label counts, 2 seeds, 4 methods), its files parsed; solve recovering a pose.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cli_test_util.h"
#include "render/image_io.h"
#include "rig/builtin.h"
#include "rig/evaluator.h"
#include "rig/mesh_io.h"
#include "sequence/sequence_io.h"
#include "svg_test_util.h"

namespace fs = std::filesystem;

namespace {

using cli_test::rigmap;
using cli_test::RunResult;
using cli_test::slurp;

std::string out_dir(const std::string& name) {
  const fs::path d = fs::path(RIGMAP_TEST_OUTPUT) / "cli_eval" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(slurp(path));
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

const char* kReduced =
    "eval --source builtin:performance --truth builtin:artist --labels 6,12 --seeds 2 "
    "--methods rls-lle-rbf,svr-none-rbf,rls-none-linear-loo,label-mean";

TEST(CliEval, ReducedEvaluationWritesParseableFiles) {
  const std::string dir = out_dir("reduced");
  const RunResult r = rigmap(std::string(kReduced) + " -o '" + dir + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("eval: 24 runs in"), std::string::npos) << r.output;  // its progress
  const auto csv = read_csv(dir + "/results.csv");
  ASSERT_FALSE(csv.empty());
  const std::vector<std::string> header = {"method",    "selection", "labels",
                                           "seed",      "rmse",      "max_error",
                                           "roughness", "crosstalk", "fit_seconds"};
  EXPECT_EQ(csv[0], header);
  // 2 label counts x (suggested once + random x 2 seeds) x 4 methods.
  ASSERT_EQ(csv.size(), 1u + 2 * 3 * 4);
  std::map<std::string, double> rmse_at_12;  // suggested, l = 12
  for (size_t i = 1; i < csv.size(); ++i) {
    ASSERT_EQ(csv[i].size(), header.size()) << "row " << i;
    for (size_t c = 4; c < header.size(); ++c) {
      const double v = std::stod(csv[i][c]);
      EXPECT_TRUE(std::isfinite(v) && v >= 0.0) << csv[i][c];
    }
    if (csv[i][1] == "suggested") {
      EXPECT_EQ(csv[i][3], "0");
    }
    if (csv[i][1] == "suggested" && csv[i][2] == "12") rmse_at_12[csv[i][0]] = std::stod(csv[i][4]);
  }
  ASSERT_EQ(rmse_at_12.size(), 4u);
  // The label mean is the floor: the kernel method beats it.
  EXPECT_LT(rmse_at_12["rls-lle-rbf"], rmse_at_12["label-mean"]);
  const std::string md = slurp(dir + "/report.md");
  EXPECT_NE(md.find("| rls-lle-rbf |"), std::string::npos);
  EXPECT_NE(md.find("± "), std::string::npos);  // spread over the seeds
  EXPECT_NE(md.find("Cross-talk"), std::string::npos);
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".pdf") {  // every figure also as PDF (render_pdf_test checks)
      EXPECT_TRUE(fs::exists(fs::path(e.path()).replace_extension(".png"))) << e.path();
      EXPECT_EQ(slurp(e.path().string()).rfind("%PDF-", 0), 0u) << e.path();
      continue;
    }
    if (e.path().extension() == ".svg") {
      EXPECT_TRUE(fs::exists(fs::path(e.path()).replace_extension(".png"))) << e.path();
      EXPECT_TRUE(fs::exists(fs::path(e.path()).replace_extension(".pdf"))) << e.path();
      std::string error;
      if (!svg_test::python().empty()) {
        const nlohmann::json svg = svg_test::summary(e.path().string(), error);
        ASSERT_TRUE(svg.is_object()) << e.path() << ": " << error;
        EXPECT_GE(svg["counts"].value("text", 0), 5) << e.path();  // title, axis label, ticks
      }
      continue;
    }
    if (e.path().extension() != ".png") {
      EXPECT_TRUE(e.path().filename() == "report.md" || e.path().filename() == "results.csv")
          << "unexpected " << e.path();
      continue;
    }
    const render::Image im = render::read_image(e.path().string());
    EXPECT_GE(im.width, 600);
    EXPECT_GE(im.height, 200);
    EXPECT_NE(md.find(e.path().filename().string()), std::string::npos);
    EXPECT_TRUE(fs::exists(fs::path(e.path()).replace_extension(".svg"))) << e.path();
    ++pngs;
  }
  EXPECT_GE(pngs, 5);  // rmse per solver group and selection, cross-talk per selection, views
  // The error views: the truth on builtin:character (the built-in artist's rig), the three best
  // methods at 12 labels (the count nearest 12), each with its error view, on 4 frames.
  const size_t views = md.find("## Error views");
  ASSERT_NE(views, std::string::npos) << md;
  EXPECT_NE(md.find("at 12 labels (suggested)", views), std::string::npos) << md;
  EXPECT_NE(md.find("![views.png](views.png)", views), std::string::npos) << md;
  const render::Image figure = render::read_image(dir + "/views.png");
  EXPECT_GT(figure.width, 7 * 192);   // truth, 3 methods, 3 error views
  EXPECT_GT(figure.height, 4 * 192);  // 4 frames
  if (!svg_test::python().empty()) {
    std::string error;
    const nlohmann::json svg = svg_test::summary(dir + "/views.svg", error);
    ASSERT_TRUE(svg.is_object()) << error;
    const std::string texts = svg.value("texts", nlohmann::json::array()).dump();
    EXPECT_NE(texts.find("\"truth\""), std::string::npos) << texts;
    EXPECT_NE(texts.find("error: rls-lle-rbf"), std::string::npos) << texts;
    EXPECT_NE(texts.find("frame "), std::string::npos) << texts;
    EXPECT_EQ(svg["counts"].value("image", 0), 4 * 7);  // every tile embedded
  }
  // Deterministic: a second run gives the same numbers except the timings (without the views:
  // --views 0 writes none).
  const std::string dir2 = out_dir("reduced_again");
  ASSERT_EQ(rigmap(std::string("-q ") + kReduced + " --views 0 -o '" + dir2 + "'").status, 0);
  EXPECT_FALSE(fs::exists(dir2 + "/views.png"));
  EXPECT_EQ(slurp(dir2 + "/report.md").find("## Error views"), std::string::npos);
  const auto again = read_csv(dir2 + "/results.csv");
  ASSERT_EQ(again.size(), csv.size());
  for (size_t i = 0; i < csv.size(); ++i)
    for (size_t c = 0; c + 1 < header.size(); ++c)
      EXPECT_EQ(again[i][c], csv[i][c]) << i << "," << c;
}

TEST(CliEval, BadInvocationsFailWithoutFiles) {
  const std::string dir = out_dir("bad");
  RunResult r = rigmap("eval --source builtin:performance -o '" + dir + "/x'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--truth"), std::string::npos) << r.output;
  r = rigmap("eval --source builtin:performance --truth builtin:artist --methods rls-foo-rbf -o '" +
             dir + "/y'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("rls-foo-rbf"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/y/results.csv"));
  r = rigmap("eval --source builtin:performance --truth builtin:artist --labels 1 -o '" + dir +
             "/z'");
  EXPECT_EQ(r.status, 2) << r.output;
  // The views' options are checked before the evaluation runs.
  r = rigmap(std::string(kReduced) + " --view-methods rls-lle-rbf,svr-lle-rbf -o '" + dir + "/v'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--view-methods: 'svr-lle-rbf'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/v/results.csv"));
  // A truth rig the truth drives nothing of.
  r = rigmap(std::string(kReduced) + " --truth-rig builtin:actor -o '" + dir + "/t'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("none of its channels names a parameter of the rig 'builtin:actor'"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir + "/t/results.csv"));
  r = rigmap(std::string(kReduced) + " --gl vulkan -o '" + dir + "/g'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--gl"), std::string::npos) << r.output;
}

TEST(CliEval, TheMeshProtocolShowsTheCharactersErrorViews) {
  // The built-in actor onto itself, 10 frames (the rig-space solve of each is the cost).
  const std::string dir = out_dir("mesh_views");
  const RunResult r = rigmap(
      "-q eval --source builtin:performance --actor builtin:actor --character builtin:actor "
      "--every 24 --labels 4 --selection suggested --methods rls-none-linear,label-mean "
      "--views 2 --view-size 64 -o '" +
      dir + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string md = slurp(dir + "/report.md");
  const size_t views = md.find("## Error views");
  ASSERT_NE(views, std::string::npos) << md;
  // label-mean is the floor, not a view; the frames are named.
  EXPECT_NE(md.find("The truth, rls-none-linear and each", views), std::string::npos) << md;
  EXPECT_NE(md.find("in controls (RMS): ", views), std::string::npos) << md;
  EXPECT_NE(md.find("(of every 24th frame: the take's rows ", views), std::string::npos) << md;
  const render::Image figure = render::read_image(dir + "/views.png");
  EXPECT_GT(figure.width, 3 * 64);   // truth, the method, its error view
  EXPECT_GT(figure.height, 2 * 64);  // 2 frames
  EXPECT_TRUE(fs::exists(dir + "/views.svg"));
}

TEST(CliEval, SolveRecoversTheControlsOfAPosedMesh) {
  const std::string dir = out_dir("solve");
  const rig::Rig c = rig::builtin_character();
  Eigen::VectorXd truth = c.default_parameters();
  truth[c.parameter_index("mouth_open")] = 0.45;
  truth[c.parameter_index("smile")] = -0.3;
  truth[c.parameter_index("brows")] = 0.5;
  truth[c.parameter_index("eyes_x")] = 0.2;
  rig::Evaluator ev(c);
  fs::create_directories(dir + "/meshes");
  rig::write_obj(ev.evaluate(truth), dir + "/meshes/f000.obj");
  rig::write_obj(ev.evaluate(c.default_parameters()), dir + "/meshes/f001.obj");
  RunResult r = rigmap("solve --rig builtin:character --mesh '" + dir + "/meshes/f000.obj' -o '" +
                       dir + "/one.csv'");
  ASSERT_EQ(r.status, 0) << r.output;
  const retarget::Sequence one = retarget::read_sequence(dir + "/one.csv");
  ASSERT_EQ(one.num_frames(), 1);
  ASSERT_EQ(one.channels, c.parameter_names());
  for (int i = 0; i < truth.size(); ++i)
    EXPECT_NEAR(one.values(0, i), truth[i], 1e-3) << one.channels[i];
  r = rigmap("solve --rig builtin:character --meshes '" + dir + "/meshes' -o '" + dir +
             "/seq.csv'");
  ASSERT_EQ(r.status, 0) << r.output;
  const retarget::Sequence seq = retarget::read_sequence(dir + "/seq.csv");
  ASSERT_EQ(seq.num_frames(), 2);
  for (int i = 0; i < truth.size(); ++i) EXPECT_NEAR(seq.values(1, i), 0.0, 1e-3);
  // Another topology: exit 2, nothing written.
  r = rigmap("solve --rig builtin:actor --mesh '" + dir + "/meshes/f000.obj' -o '" + dir +
             "/bad.csv'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/bad.csv"));
}

}  // namespace
