// PositionCheck (the planner check's imagined position error) and track_errors, on latents whose
// decoding is known: a fixed linear map of the body's {vx, y, z} padded with noise dimensions.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "position_check.h"

namespace prospec::tools {
namespace {

constexpr double kDt = 0.05;

TEST(TrackErrors, ZeroForTheTrueTargetsAndTheIntegratedOffsetOtherwise) {
  const std::vector<Point3> positions{{0, 0, 1.0}, {0.1, 0, 1.1}, {0.3, 0, 1.0}};
  const std::vector<Point3> exact{{0, 0, 1.0}, {2, 0, 1.1}, {4, 0, 1.0}};  // vx = dx / dt
  for (double e : track_errors(exact, positions, kDt)) EXPECT_NEAR(e, 0.0, 1e-12);
  // vx 1 m/s too fast at every step: x is off by 0.05 m after one step, 0.1 after two; z off by
  // 0.2 at the second step as well.
  const std::vector<Point3> off{{0, 0, 1.0}, {3, 0, 1.1}, {5, 0, 1.2}};
  const auto e = track_errors(off, positions, kDt);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_NEAR(e[0], 0.05, 1e-12);
  EXPECT_NEAR(e[1], std::hypot(0.1, 0.2), 1e-12);
  EXPECT_THROW(track_errors({{0, 0, 0}}, positions, kDt), std::invalid_argument);
}

class PositionCheckTest : public ::testing::Test {
 protected:
  static constexpr int64_t kLatent = 8;
  // A latent that holds the body's {vx, y, z} linearly (a fixed mixing) plus noise dimensions.
  torch::Tensor latent_of(const Point3& target, double noise) {
    auto t = torch::tensor({float(target[0]), float(target[1]), float(target[2])});
    return torch::matmul(mixing_, t) + noise * torch::randn({kLatent}, generator_);
  }
  // A walk of the body: forward at a varying speed, bobbing in z.
  std::vector<Point3> walk(int n, double phase) {
    std::vector<Point3> p;
    double x = 0;
    for (int i = 0; i < n; ++i) {
      x += kDt * (1.0 + 0.5 * std::sin(0.3 * i + phase));
      p.push_back({x, 0.0, 1.2 + 0.1 * std::cos(0.2 * i + phase)});
    }
    return p;
  }
  void SetUp() override {
    torch::set_num_threads(1);  // tiny matrices: threads only contend
    torch::manual_seed(3);
    mixing_ = torch::randn({kLatent, 3});
  }
  at::Generator generator_ = at::detail::createCPUGenerator(11);
  torch::Tensor mixing_;
};

TEST_F(PositionCheckTest, RefusesToMeasureBeforeFittingAndMismatchedSizes) {
  PositionCheck::Options options;
  options.steps = 10;
  PositionCheck check(kLatent, kDt, options);
  EXPECT_THROW(check.fit(), std::logic_error);  // no pairs
  const auto p = walk(3, 0.0);
  std::vector<torch::Tensor> real{latent_of({0, 0, 1}, 0), latent_of({1, 0, 1}, 0)};
  EXPECT_THROW(check.measure(torch::zeros({3, kLatent}), real, {p[0], p[1]}), std::logic_error);
  check.add(real[0], p[0], nullptr);
  check.fit();
  EXPECT_THROW(check.measure(torch::zeros({3, kLatent}), real, p), std::invalid_argument);
  EXPECT_THROW(check.measure(torch::zeros({1, kLatent}), real, {p[0], p[1]}),
               std::invalid_argument);
}

TEST_F(PositionCheckTest, AFittedProbeTracksTheRealLatentsAndAWrongImaginationIsFurtherOff) {
  PositionCheck::Options options;
  options.steps = 1500;
  PositionCheck check(kLatent, kDt, options);
  for (double phase : {0.0, 1.0, 2.0, 3.0}) {  // training episodes
    const auto p = walk(200, phase);
    for (size_t i = 0; i < p.size(); ++i) {
      const Point3* before = i ? &p[i - 1] : nullptr;
      check.add(latent_of(agent::probe_target(p[i], before, kDt), 0.01), p[i], before);
    }
  }
  EXPECT_EQ(check.pairs(), 800);
  EXPECT_LT(check.fit(), 0.01);
  // A held-out stretch of 7 steps (another phase): the real latents and an imagination that
  // equals them have the same small error; one whose latents drift has a larger one.
  const auto p = walk(60, 4.5);
  const std::vector<Point3> positions(p.begin() + 50, p.begin() + 57);
  std::vector<torch::Tensor> real;
  for (size_t j = 0; j < positions.size(); ++j) {
    real.push_back(latent_of(agent::probe_target(positions[j], &p[49 + j], kDt), 0.01));
  }
  const auto same = check.measure(torch::stack(real), real, positions);
  ASSERT_EQ(same.imagined.size(), 6u);
  for (size_t j = 0; j < 6; ++j) {
    EXPECT_DOUBLE_EQ(same.imagined[j], same.real[j]);
    EXPECT_LT(same.real[j], 0.05) << "step " << j + 1;
  }
  EXPECT_LT(same.probe_mse, 0.01);
  auto drifted = torch::stack(real).clone();
  for (int64_t j = 1; j < drifted.size(0); ++j)
    drifted[j] += 0.3 * double(j) * mixing_.select(1, 2);
  const auto off = check.measure(drifted, real, positions);
  for (size_t j = 0; j < 6; ++j) EXPECT_GT(off.imagined[j], same.imagined[j] + 0.1 * (j + 1));
  EXPECT_DOUBLE_EQ(off.probe_mse, same.probe_mse);  // the real latents' decoding is unchanged
}

}  // namespace
}  // namespace prospec::tools
