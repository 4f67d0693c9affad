// Real data: a Live Link Face take as the source (its first 600 frames, 20 s: the kernel methods
// cost N^3, and the suite runs again under the sanitizers), a known smooth nonlinear rig target
// made from its channels, 12 suggested labels. Every one of the 18 methods must predict the
// unlabelled frames better than the mean of the labels. Which method wins is printed, not asserted.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "retarget/model.h"
#include "retarget/suggest.h"
#include "sequence/sequence_io.h"

namespace {

double column(const retarget::Sequence& s, int row, const char* name) {
  const int c = s.channel_index(name);
  EXPECT_GE(c, 0) << name;
  return c < 0 ? 0.0 : s.values(row, c);
}

// Six rig parameters, smooth and nonlinear in the ARKit coefficients.
Eigen::RowVectorXd rig_target(const retarget::Sequence& s, int r) {
  Eigen::RowVectorXd y(6);
  const double jaw = column(s, r, "JawOpen"), close = column(s, r, "MouthClose");
  const double smile = column(s, r, "MouthSmileLeft") + column(s, r, "MouthSmileRight");
  const double blink = column(s, r, "EyeBlinkLeft"), brow = column(s, r, "BrowInnerUp");
  const double funnel = column(s, r, "MouthFunnel"), pucker = column(s, r, "MouthPucker");
  y << std::tanh(3.0 * (jaw - close)), 1.0 / (1.0 + std::exp(-4.0 * (smile - 0.3))),
      blink * blink + 0.5 * brow, std::sqrt(0.05 + funnel * pucker), jaw * (1.0 - smile),
      std::sin(2.0 * brow + blink);
  return y;
}

}  // namespace

TEST(RealData, EveryMethodBeatsTheLabelMeanOnALiveLinkFaceTake) {
  const std::string path = std::string(RIGMAP_SHARED_DATA) + "/livelinkface/S07-001.csv";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "needs " << path;
  const retarget::Sequence s = retarget::read_sequence(path);
  ASSERT_GT(s.num_frames(), 1000);
  const int N = 600;
  const Eigen::MatrixXd X = s.values.topRows(N);
  const std::vector<uint8_t> valid =
      s.valid.empty() ? std::vector<uint8_t>{}
                      : std::vector<uint8_t>(s.valid.begin(), s.valid.begin() + N);
  Eigen::MatrixXd Y(N, 6);
  for (int r = 0; r < N; ++r) Y.row(r) = rig_target(s, r);
  const std::vector<int> labels = retarget::suggest_frames(X, 12, valid);
  ASSERT_EQ(labels.size(), 12u);
  Eigen::MatrixXd YL(12, 6);
  for (int i = 0; i < 12; ++i) YL.row(i) = Y.row(labels[i]);
  std::vector<uint8_t> unlabelled(N, 1);
  for (int r : labels) unlabelled[r] = 0;
  for (int r = 0; r < N; ++r)
    if (!valid.empty() && !valid[r]) unlabelled[r] = 0;
  auto rmse = [&](const Eigen::MatrixXd& F) {
    double sum = 0;
    long count = 0;
    for (int r = 0; r < N; ++r) {
      if (!unlabelled[r]) continue;
      sum += (F.row(r) - Y.row(r)).squaredNorm();
      count += 6;
    }
    return std::sqrt(sum / count);
  };
  const Eigen::MatrixXd mean = YL.colwise().mean().replicate(N, 1);
  const double baseline = rmse(mean);
  std::printf(
      "%s: first %d of %d frames x %d channels, 12 suggested labels; label-mean RMSE %.4f\n",
      path.c_str(), N, s.num_frames(), s.num_channels(), baseline);
  std::string best;
  double best_err = baseline;
  for (const std::string& name : retarget::method_names()) {
    const auto t0 = std::chrono::steady_clock::now();
    const retarget::Model model = retarget::fit(X, labels, YL, retarget::parse_method(name), valid);
    const Eigen::MatrixXd F = model.apply(X);
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double err = rmse(F);
    std::printf("  %-22s unlabelled RMSE %.4f (%.0f%% of baseline) %.2f s\n", name.c_str(), err,
                100.0 * err / baseline, secs);
    EXPECT_TRUE(F.allFinite()) << name;
    EXPECT_TRUE(std::isfinite(err)) << name;
    EXPECT_LT(err, baseline) << name;
    if (err < best_err) {
      best_err = err;
      best = name;
    }
  }
  std::printf("  lowest error: %s\n", best.c_str());
}
