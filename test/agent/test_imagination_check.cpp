// ImaginationCheck: realised tracks and errors against values worked out here. The "model" is
// z_{j+1} = z_j + a_j, so its open-loop prediction is known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "prospec/agent/imagination_check.h"

namespace prospec::agent {
namespace {

ImagineFn additive_model() {
  return [](const Latent& z0, const std::vector<std::vector<double>>& actions) {
    std::vector<Latent> out{z0};
    for (const auto& a : actions) {
      Latent next = out.back();
      for (size_t i = 0; i < next.size(); ++i) next[i] += static_cast<float>(a[i]);
      out.push_back(next);
    }
    return out;
  };
}

double dist(const Point3& a, const Point3& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

double mse2(const Latent& a, const Latent& b) {
  return ((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1])) / 2.0;
}

TEST(ImaginationCheck, ACheckCompletesAfterTStepsWithTheTruePositionsAndErrors) {
  ImaginationCheck check(additive_model());
  const std::vector<Point3> p = {{0, 0, 1}, {0.1, 0, 1.1}, {0.25, 0, 1.05}};
  const std::vector<Latent> z = {{0.f, 1.f}, {0.5f, 1.0f}, {0.75f, 2.0f}};
  const std::vector<std::vector<double>> a = {{0.5, 0.25}, {0.5, -0.5}, {0.0, 0.0}};
  const std::vector<Point3> imagined = {p[0], {0.2, 0, 1.0}, {0.3, 0.1, 1.0}};
  EXPECT_TRUE(check.record(p[0], z[0], a[0], &imagined).empty());
  EXPECT_TRUE(check.waiting());
  EXPECT_TRUE(check.record(p[1], z[1], a[1], nullptr).empty());
  auto done = check.record(p[2], z[2], a[2], nullptr);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].realised, p);  // the start and the t positions that followed
  EXPECT_EQ(done[0].imagined, imagined);
  EXPECT_FALSE(check.waiting());

  const auto e = check.take_errors();
  EXPECT_EQ(e.checks, 1u);
  ASSERT_EQ(e.position.size(), 2u);
  EXPECT_NEAR(e.position[0], dist(imagined[1], p[1]), 1e-6);
  EXPECT_NEAR(e.position[1], dist(imagined[2], p[2]), 1e-6);
  // The model from z0 under the executed a0, a1: (0.5, 1.25), then (1.0, 0.75).
  ASSERT_EQ(e.model_latent.size(), 2u);
  EXPECT_NEAR(e.model_latent[0], mse2({0.5f, 1.25f}, z[1]), 1e-6);
  EXPECT_NEAR(e.model_latent[1], mse2({1.0f, 0.75f}, z[2]), 1e-6);
  ASSERT_EQ(e.still_latent.size(), 2u);
  EXPECT_NEAR(e.still_latent[0], mse2(z[0], z[1]), 1e-6);
  EXPECT_NEAR(e.still_latent[1], mse2(z[0], z[2]), 1e-6);
  EXPECT_TRUE(std::isnan(e.probe));  // no probe sample given
}

TEST(ImaginationCheck, OverlappingChecksAreAveragedPerHorizonStep) {
  ImaginationCheck check(additive_model());
  // Positions move +1 in x per step; each plan imagines +0.5 per step from its start.
  auto pos = [](int n) { return Point3{static_cast<double>(n), 0, 0}; };
  auto plan = [&](int n) { return std::vector<Point3>{pos(n), {n + 0.5, 0, 0}, {n + 1.0, 0, 0}}; };
  const Latent z{0.f, 0.f};
  const std::vector<double> a{0.0, 0.0};
  size_t completed = 0;
  for (int n = 0; n < 5; ++n) {
    auto imagined = plan(n);
    completed += check.record(pos(n), z, a, &imagined).size();
  }
  EXPECT_EQ(completed, 3u);  // the plans of steps 0, 1, 2
  const auto e = check.take_errors();
  EXPECT_EQ(e.checks, 3u);
  EXPECT_NEAR(e.position[0], 0.5, 1e-9);  // |n+0.5 - (n+1)|
  EXPECT_NEAR(e.position[1], 1.0, 1e-9);  // |n+1 - (n+2)|
  EXPECT_NEAR(e.model_latent[1], 0.0, 1e-9);
  // take_errors starts over.
  const auto again = check.take_errors();
  EXPECT_EQ(again.checks, 0u);
  EXPECT_TRUE(again.position.empty());
}

TEST(ImaginationCheck, ABrokenSegmentDropsOpenChecks) {
  ImaginationCheck check(additive_model());
  const std::vector<Point3> imagined = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  check.record({0, 0, 0}, {0.f}, {0.0}, &imagined);
  check.record({1, 0, 0}, {0.f}, {0.0}, nullptr);
  check.break_segment();  // e.g. the episode ended, or an observation was refused
  EXPECT_FALSE(check.waiting());
  EXPECT_TRUE(check.record({5, 0, 0}, {0.f}, {0.0}, nullptr).empty());
  EXPECT_EQ(check.take_errors().checks, 0u);
}

TEST(ImaginationCheck, ProbeErrorIsThePerTargetMeanSquare) {
  ImaginationCheck check(additive_model());
  check.probe_sample({1, 2, 3}, {1, 2, 3});
  check.probe_sample({1, 0, 0}, {0, 0, 2});  // (1 + 0 + 4) / 3
  EXPECT_NEAR(check.take_errors().probe, (0.0 + 5.0 / 3.0) / 2.0, 1e-6);
}

}  // namespace
}  // namespace prospec::agent
