// Config: defaults are Table 14, parse errors name the key, overrides, every field's YAML round
// trip, and the shipped config files.
#include <gtest/gtest.h>

#include <sched.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <variant>

#include "prospec/core/config.h"
#include "prospec/core/config_field.h"
#include "prospec/task_table.h"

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

// learner_threads 0: the process's cores (one fewer beside async acting), capped by
// OMP_NUM_THREADS where it is set; a number given is taken as it is.
TEST(ConfigTest, AutoLearnerThreadsAreTheCoresCappedByOmpNumThreads) {
  const char* was = std::getenv("OMP_NUM_THREADS");
  const std::optional<std::string> saved = was ? std::optional<std::string>(was) : std::nullopt;
  cpu_set_t set;
  CPU_ZERO(&set);
  ASSERT_EQ(sched_getaffinity(0, sizeof set, &set), 0);
  const int cores = CPU_COUNT(&set);
  SystemConfig system;
  ASSERT_EQ(system.learner_threads, 0);
  unsetenv("OMP_NUM_THREADS");
  EXPECT_EQ(system.learner_threads_for(false), cores);
  EXPECT_EQ(system.learner_threads_for(true), std::max(1, cores - 1));
  setenv("OMP_NUM_THREADS", "1", 1);
  EXPECT_EQ(system.learner_threads_for(false), 1);
  EXPECT_EQ(system.learner_threads_for(true), 1);
  setenv("OMP_NUM_THREADS", "not a number", 1);
  EXPECT_EQ(system.learner_threads_for(false), cores);
  system.learner_threads = 3;
  EXPECT_EQ(system.learner_threads_for(false), 3);
  if (saved) {
    setenv("OMP_NUM_THREADS", saved->c_str(), 1);
  } else {
    unsetenv("OMP_NUM_THREADS");
  }
}

TEST(ConfigTest, ErrorsNameTheKey) {
  EXPECT_NE(error_of([] { parse_config("sac: {batch_size: abc}"); }).find("sac.batch_size"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_config("sac: {batch_sise: 3}"); }).find("sac.batch_sise"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_config("sac: {discount: 1.5}"); }).find("sac.discount"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_config("env: {task: 'walker walk'}"); }).find("env.task"),
            std::string::npos);
  EXPECT_EQ(parse_config("env: {task: ur5_reach}").env.task, "ur5_reach")
      << "a robot's task is any name";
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

// A valid value of `field` other than its default: a boolean flipped, another word of its list,
// or the default moved a little within the range.
ConfigValue other_value(const ConfigField& field) {
  const ConfigValue standard = field.get(Config{});
  return std::visit(
      [&](const auto& d) -> ConfigValue {
        using T = std::decay_t<decltype(d)>;
        if constexpr (std::is_same_v<T, bool>) {
          return !d;
        } else if constexpr (std::is_same_v<T, std::string>) {
          for (auto it = field.range.words.rbegin(); it != field.range.words.rend(); ++it) {
            if (*it != d) return *it;
          }
          return d + "_other";
        } else {
          const double x = static_cast<double>(d);
          for (double candidate : {x * 1.25, x * 0.75, x + 1, x - 1, x + 0.5, x - 0.5}) {
            const ConfigValue value = static_cast<T>(candidate);
            if (value != standard && !field.range.problem(value)) return value;
          }
          ADD_FAILURE() << field.dotted_key() << ": no other value in its range";
          return d;
        }
      },
      standard);
}

Config with_every_field_changed() {
  Config c;
  for (const auto& field : config_fields()) field.set(c, other_value(field));
  return c;
}

TEST(ConfigTest, EveryFieldRoundTripsThroughYamlAtAValueOtherThanItsDefault) {
  const Config changed = with_every_field_changed();
  ASSERT_NO_THROW(validate(changed));
  const Config back = parse_config(to_yaml(changed));
  for (const auto& field : config_fields()) {
    EXPECT_NE(field.get(changed), field.get(Config{})) << field.dotted_key();
    EXPECT_EQ(field.get(back), field.get(changed)) << field.dotted_key();
  }
  EXPECT_DOUBLE_EQ(parse_config("sac: {discount: 0.123456789012345}").sac.discount,
                   0.123456789012345);
}

TEST(ConfigTest, EveryFieldCanBeSetByAnOverride) {
  const Config changed = with_every_field_changed();
  std::vector<std::string> assignments;
  for (const auto& field : config_fields()) {
    assignments.push_back(field.dotted_key() + "=" + config_value_text(field.get(changed)));
  }
  Config c;
  apply_overrides(c, assignments);
  for (const auto& field : config_fields()) {
    EXPECT_EQ(field.get(c), field.get(changed)) << field.dotted_key();
  }
}

// The number of members of aggregate T: the most arguments T{...} accepts.
struct AnyMember {
  template <typename T>
  operator T() const;
};
template <typename T, typename... A>
constexpr auto brace_constructible(int) -> decltype(T{std::declval<A>()...}, true) {
  return true;
}
template <typename T, typename... A>
constexpr bool brace_constructible(...) {
  return false;
}
template <typename T, typename... A>
constexpr size_t member_count() {
  if constexpr (brace_constructible<T, A..., AnyMember>(0)) {
    return member_count<T, A..., AnyMember>();
  } else {
    return sizeof...(A);
  }
}

size_t fields_in(const std::string& section) {
  size_t n = 0;
  for (const auto& field : config_fields()) n += field.section == section;
  return n;
}

// A member added to a section struct without its line in config_fields() is neither read,
// written nor validated: caught here.
TEST(ConfigTest, TheFieldListNamesEveryMember) {
  EXPECT_EQ(fields_in("env"), member_count<EnvConfig>());
  EXPECT_EQ(fields_in("render"), member_count<RenderConfig>());
  EXPECT_EQ(fields_in("augmentation"), member_count<AugmentationConfig>());
  EXPECT_EQ(fields_in("network"), member_count<NetworkConfig>());
  EXPECT_EQ(fields_in("sac"), member_count<SacConfig>());
  EXPECT_EQ(fields_in("replay"), member_count<ReplayConfig>());
  EXPECT_EQ(fields_in("aux"), member_count<AuxiliaryConfig>());
  EXPECT_EQ(fields_in("train"), member_count<TrainConfig>());
  EXPECT_EQ(fields_in("system"), member_count<SystemConfig>());
  EXPECT_EQ(fields_in("prospec"), member_count<ProSpecConfig>());
  EXPECT_EQ(member_count<Config>(), 10u);    // the sections above
  EXPECT_EQ(member_count<EnvConfig>(), 7u);  // the counter itself counts
}

TEST(ConfigTest, ProSpecDefaultsAreTable14) {
  const auto c = parse_config("").prospec;
  EXPECT_TRUE(c.planner_enabled);
  EXPECT_EQ(c.planner_candidates, 3);
  EXPECT_EQ(c.planner_horizon, 6);
  EXPECT_EQ(c.virtual_trajectories, 10);
  EXPECT_EQ(c.cycle_batch, 128);
  EXPECT_EQ(c.cycle_rampup_end_env_steps, 50000);
  EXPECT_EQ(c.prediction_batch, 0);  // the whole SAC batch
  EXPECT_DOUBLE_EQ(c.lambda_pred, 1.0);
  EXPECT_DOUBLE_EQ(c.lambda_c, 1.0);
  EXPECT_EQ(c.dynamics, "flow");
  EXPECT_TRUE(c.cycle_loss);
}

TEST(ConfigTest, BadProSpecValuesNameTheKey) {
  const std::pair<const char*, const char*> cases[] = {
      {"planner_candidats: 3", "prospec.planner_candidats"},  // unknown key
      {"planner_candidates: 0", "prospec.planner_candidates"},
      {"planner_candidates: three", "prospec.planner_candidates"},
      {"planner_horizon: -1", "prospec.planner_horizon"},
      {"planner_rollout_policy: best", "prospec.planner_rollout_policy"},
      {"dynamics: lstm", "prospec.dynamics"},
      {"lambda_c: -1", "prospec.lambda_c"},
      {"virtual_trajectories: 0", "prospec.virtual_trajectories"},
      {"cycle_loss: maybe", "prospec.cycle_loss"},
      {"dynamics: mlp", "prospec.cycle_loss"},  // the MLP has no inverse
      {"prediction_loss: false", "prospec.planner_enabled"},
      {"projection_target_tau: 1.5", "prospec.projection_target_tau"},
      {"cycle_distance: cosine", "prospec.cycle_distance"},
      {"{prediction_loss: false, planner_enabled: false, cycle_distance: projected}",
       "prospec.cycle_distance"},
      {"prediction_batch: -1", "prospec.prediction_batch"},
      {"latent_consistency_gradient: critic", "prospec.latent_consistency_gradient"},
      {"latent_consistency_decay: 0", "prospec.latent_consistency_decay"},
      {"latent_consistency_decay: 1.5", "prospec.latent_consistency_decay"},
      {"{prediction_steps: 3, latent_consistency_steps: 4}", "prospec.latent_consistency_steps"},
      {"cycle_rampup_end: 50000", "prospec.cycle_rampup_end_env_steps"},  // the old name
  };
  for (const auto& [yaml, key] : cases) {
    const std::string map = yaml[0] == '{' ? yaml : "{" + std::string(yaml) + "}";
    EXPECT_NE(error_of([&] { parse_config("prospec: " + map); }).find(key), std::string::npos)
        << yaml;
  }
  EXPECT_NE(error_of([] { parse_config("prospec: [1, 2]"); }).find("prospec"), std::string::npos);
  EXPECT_NO_THROW(parse_config("prospec: {dynamics: mlp, cycle_loss: false}"));
  ProSpecConfig mlp_with_cycle;
  mlp_with_cycle.dynamics = "mlp";
  EXPECT_THROW(validate(mlp_with_cycle), ConfigError);
}

TEST(ConfigTest, RenamedKeysAreToldTheirNewNames) {
  EXPECT_NE(error_of([] {
              parse_config("sac: {initial_random_steps: 5}");
            }).find("sac.initial_random_env_steps"),
            std::string::npos);
  Config c;
  EXPECT_NE(error_of([&] {
              apply_overrides(c, {"sac.actor_update_freq=2"});
            }).find("sac.actor_update_every_updates"),
            std::string::npos);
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
  // A task our simulator does not have is a valid env.task (a robot's); the simulator refuses
  // it (TaskRegistry.MakesEveryListedTaskUnderItsName, test_environment.cpp).
}

// Every task of the one table (task_table.h) is a valid env.task and has its shipped config,
// whose action repeat is the table's (the simulator's default: the agent refuses a simulator
// that repeats otherwise).
TEST(ConfigTest, EveryTaskHasItsConfigFile) {
  const std::string dir = std::string(PROSPEC_SOURCE_DIR) + "/config/";
  for (const auto& entry : kTasks) {
    const std::string task(entry.name);
    const auto config = load_config_file(dir + task + ".yaml");
    EXPECT_EQ(config.env.task, task);
    EXPECT_EQ(config.env.action_repeat, entry.action_repeat) << task;
    EXPECT_NO_THROW(parse_config("env: {task: " + task + "}")) << task;
  }
}

// Every shipped profile applies on top of every task's config: a key a profile misspells or a
// value out of range would stop a user's run at its first line.
TEST(ConfigTest, EveryShippedProfileAppliesToEveryTask) {
  const std::filesystem::path dir = std::filesystem::path(PROSPEC_SOURCE_DIR) / "config";
  int profiles = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "profiles")) {
    if (entry.path().extension() != ".yaml") continue;
    ++profiles;
    for (const auto& task : kTasks) {
      const std::string name(task.name);
      Config config = load_config_file((dir / (name + ".yaml")).string());
      EXPECT_NO_THROW(apply_profile_file(config, entry.path().string()))
          << entry.path() << " on " << name;
    }
  }
  EXPECT_GE(profiles, 2);  // cpu_state and cpu_pixels at least
}

}  // namespace
}  // namespace prospec::core
