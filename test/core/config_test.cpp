// Config: defaults are Table 14, parse errors name the key, overrides, YAML round trip, and the
// shipped config files.
#include <gtest/gtest.h>

#include <utility>

#include "prospec/core/config.h"

namespace prospec::core {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigTest, DefaultsAreTable14) {
  const Config c = parse_config("");
  EXPECT_EQ(c.sac.batch_size, 512);
  EXPECT_DOUBLE_EQ(c.sac.critic_tau, 0.01);
  EXPECT_DOUBLE_EQ(c.sac.encoder_tau, 0.05);
  EXPECT_DOUBLE_EQ(c.sac.init_temperature, 0.1);
  EXPECT_DOUBLE_EQ(c.sac.alpha_beta1, 0.5);
  EXPECT_EQ(c.replay.capacity, 100000);
  EXPECT_EQ(c.env.frame_stack, 3);
  EXPECT_EQ(c.sac.initial_random_env_steps, 1000);
  EXPECT_EQ(c.prospec.planner_candidates, 3);
}

TEST(ConfigTest, ErrorsNameTheKey) {
  EXPECT_NE(error_of([] { parse_config("sac: {batch_size: abc}"); }).find("sac.batch_size"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_config("sac: {batch_sise: 3}"); }).find("sac.batch_sise"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_config("sac: {discount: 1.5}"); }).find("sac.discount"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_config("env: {task: humanoid_walk}"); }).find("env.task"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_config("nonsense: {a: 1}"); }).find("nonsense"), std::string::npos);
  EXPECT_NE(error_of([] { parse_config("env: [1, 2]"); }).find("env"), std::string::npos);
  EXPECT_NE(error_of([] { parse_config("env: {task: [unclosed"); }).find("YAML"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_config("env: {render_size: 80}"); }).find("env.render_size"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_config("prospec: {planner_candidates: 0}"); }).find("prospec"),
            std::string::npos);
  EXPECT_NE(error_of([] { load_config_file("/nonexistent/x.yaml"); }).find("/nonexistent/x.yaml"),
            std::string::npos);
}

TEST(ConfigTest, OverridesApplyInOrderAndRejectBadKeysWithoutChanges) {
  Config c = parse_config("");
  apply_overrides(c, {"sac.batch_size=128", "env.observation=state", "sac.batch_size=64",
                      "prospec.planner_enabled=false"});
  EXPECT_EQ(c.sac.batch_size, 64);
  EXPECT_EQ(c.env.observation, "state");
  EXPECT_FALSE(c.prospec.planner_enabled);
  const Config before = c;
  EXPECT_NE(error_of([&] { apply_overrides(c, {"sac.nope=1"}); }).find("sac.nope"),
            std::string::npos);
  EXPECT_NE(error_of([&] { apply_overrides(c, {"batch_size=1"}); }).find("section.key"),
            std::string::npos);
  EXPECT_NE(error_of([&] { apply_overrides(c, {"sac.batch_size=0"}); }).find("sac.batch_size"),
            std::string::npos);
  EXPECT_EQ(to_yaml(c), to_yaml(before));
}

TEST(ConfigTest, YamlRoundTrip) {
  Config c = parse_config("sac: {discount: 0.123456789012345, batch_size: 7}\nsystem: {seed: 99}");
  const Config back = parse_config(to_yaml(c));
  EXPECT_EQ(to_yaml(back), to_yaml(c));
  EXPECT_DOUBLE_EQ(back.sac.discount, 0.123456789012345);
  EXPECT_EQ(back.system.seed, 99u);
}

TEST(ConfigTest, ShippedConfigsParseWithTheirActionRepeats) {
  const std::string dir = std::string(PROSPEC_SOURCE_DIR) + "/config/";
  EXPECT_EQ(load_config_file(dir + "walker_walk.yaml").env.action_repeat, 2);
  EXPECT_EQ(load_config_file(dir + "walker_stand.yaml").env.action_repeat, 4);
  EXPECT_EQ(load_config_file(dir + "walker_run.yaml").env.action_repeat, 4);
  const Config cartpole = load_config_file(dir + "cartpole_swingup.yaml");
  EXPECT_EQ(cartpole.env.action_repeat, 8);
  EXPECT_EQ(cartpole.env.task, "cartpole_swingup");
  // Table 14: "2 finger spin and walker walk; 8 cartpole swingup; 4 otherwise".
  const std::pair<const char*, int> others[] = {
      {"finger_spin", 2}, {"reacher_easy", 4}, {"cheetah_run", 4}, {"ball_in_cup_catch", 4}};
  for (const auto& [task, repeat] : others) {
    const Config c = load_config_file(dir + task + ".yaml");
    EXPECT_EQ(c.env.task, task);
    EXPECT_EQ(c.env.action_repeat, repeat) << task;
  }
  EXPECT_THROW(parse_config("env: {task: finger_turn_hard}"), ConfigError);
}

}  // namespace
}  // namespace prospec::core
