// ImaginationProbe: when it asks for the step's latent and what it records (the probe's
// held-out samples only on real targets it cannot have trained on; stream 0 only); the tracks
// and the imagination check themselves are test_imagination_check's and the runtime's tests'.
#include "prospec/agent/imagination_probe.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace prospec::agent {
namespace {

constexpr int kLatent = 4;

ImaginationProbe make_probe() {
  ProbeOptions o;
  o.latent_dim = kLatent;
  o.hidden = 8;
  o.seed = 3;
  o.control_timestep = 0.01;
  return ImaginationProbe(o, 2, [](const Latent& z0, const std::vector<std::vector<double>>& a) {
    return std::vector<Latent>(a.size() + 1, z0);  // a model that predicts no change
  });
}

AgentInput input(int stream, double x) {
  AgentInput in;
  in.stream = stream;
  in.body_positions = {{x, 0.0, 1.0}};
  return in;
}

TEST(ImaginationProbeTest, AsksForTheLatentOnlyWhenSomethingNeedsIt) {
  auto probe = make_probe();
  int asked = 0;
  auto latent = [&asked] {
    ++asked;
    return Latent(kLatent, 0.5f);
  };
  Decision d;
  // Another stream: nothing, whatever the flags.
  probe.step_targets(input(1, 0.0), true);
  probe.set_step_targets_valid(1, true);
  probe.check(input(1, 0.0), true, true, latent, d);
  EXPECT_EQ(asked, 0);
  // Stream 0, not planned, not held out, no open track: nothing.
  probe.step_targets(input(0, 0.0), true);
  probe.check(input(0, 0.0), false, false, latent, d);
  EXPECT_EQ(asked, 0);
  // Held out but at a segment's start (no velocity: the targets are not real): nothing.
  probe.check(input(0, 0.0), false, true, latent, d);
  EXPECT_EQ(asked, 0);
  EXPECT_TRUE(std::isnan(probe.take_errors().probe));
  // A continuing step, held out: one sample of the probe's error.
  probe.step_targets(input(0, 0.1), false);
  probe.set_step_targets_valid(0, true);
  probe.check(input(0, 0.1), false, true, latent, d);
  EXPECT_EQ(asked, 1);
  const float error = probe.take_errors().probe;
  EXPECT_TRUE(std::isfinite(error));
  EXPECT_GE(error, 0.0f);
  // The same step, but the probe may have trained on it (not held out): no sample.
  probe.check(input(0, 0.1), false, false, latent, d);
  EXPECT_EQ(asked, 1);
}

TEST(ImaginationProbeTest, StepTargetsAreTheProbeBodysAndNeedAStream) {
  auto probe = make_probe();
  const auto first = probe.step_targets(input(0, 0.0), true);
  ASSERT_EQ(first.size(), 3u);  // {vx, y, z}
  EXPECT_EQ(first[0], 0.0f);    // no velocity at a segment's start
  const auto next = probe.step_targets(input(0, 0.02), false);
  EXPECT_NEAR(next[0], 2.0f, 1e-4f);  // 0.02 m in one 0.01 s step
  EXPECT_FLOAT_EQ(next[2], 1.0f);
  EXPECT_THROW(probe.set_step_targets_valid(2, true), std::out_of_range);
}

}  // namespace
}  // namespace prospec::agent
