// prospec_planner_check: what the prospective planner's choices are worth, measured in the
// simulator (planner_check.h). Loads a state run's checkpoint, plays episodes acting with the
// planner and, at every --every-th planned step, scores each candidate by its imagined CQ, its
// CQ under the real dynamics and the value of its first action, then prints the means
// (planner_check_summary.h) and writes them with the per-candidate scores:
//   prospec_planner_check --checkpoint runs/grid_learning_state/walker_walk/prospec/s1/checkpoint
//                         [--episodes 2] [--every 4] [--value-steps 100] [--value-rollouts 4]
//                         [--value-policy sample|mean] [--k 3 --horizon 6]
//                         [--deterministic] [--set prospec.planner_enabled=true] [--out DIR]
//                         [--probe-episodes 2] [--probe-steps 5000]
// Writes DIR/planner_check.csv (one row per candidate) and DIR/planner_check_summary.csv.
// Before the scored episodes it plays --probe-episodes more (unscored, other seeds) and fits the
// node's probe head on their real latents, so that the imagined position error is measured on
// held-out steps (position_check.h); --probe-episodes 0 leaves it out. Those episodes draw from
// the agent's acting stream first, so only --probe-episodes 0 scores the very episodes that the
// checks before this option scored (docs/results/planner_check_issue26).
#include <torch/torch.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

#include "environment_setup.h"
#include "planner_check.h"
#include "planner_check_summary.h"
#include "prospec/core/agent.h"
#include "prospec/core/error_text.h"
#include "prospec/sim/environment.h"

namespace {

namespace fs = std::filesystem;
using prospec::tools::agent_observation;

// Episode seeds far from prospec_train's training and evaluation seeds (train_main.cpp).
constexpr uint64_t kCheckSeedOffset = 900000000;
constexpr int kProbeStream = 1;  // the episode itself is stream 0

struct Options {
  std::string checkpoint, out_dir;
  std::vector<std::string> overrides;
  int episodes = 2, every = 4;
  prospec::tools::PlannerCheck::Options check;
  std::string value_policy = "sample";
  std::optional<int> k, horizon;
  bool deterministic = false;
  uint64_t seed = 1;
  int probe_episodes = 2;
  prospec::tools::PositionCheck::Options probe;
};

// Episodes for the probe: seeds apart from the scored episodes' (those count up from 0).
constexpr uint64_t kProbeEpisodeSeedOffset = 500000;

// Plays o.probe_episodes episodes acting with the planner as the scored ones do and fits
// `positions` on every step's real latent and the probe body's position there.
void fit_position_probe(prospec::core::Agent& agent, prospec::sim::Environment& env,
                        prospec::tools::PositionCheck& positions, const Options& o) {
  for (int e = 0; e < o.probe_episodes; ++e) {
    auto ts = env.reset(o.seed * kCheckSeedOffset + kProbeEpisodeSeedOffset + uint64_t(e));
    agent.begin_evaluation_episode(agent_observation(ts, false));
    std::optional<prospec::tools::Point3> before;
    while (true) {
      const auto now = ts.body_positions.at(0);
      positions.add(agent.latent_now(), now, before ? &*before : nullptr);
      before = now;
      if (ts.last) break;
      ts = env.step(agent.act(o.deterministic, true).action);
      agent.observe_evaluation(agent_observation(ts, false));
    }
  }
  const double mse = positions.fit();
  std::printf("probe: fitted on %lld real latents of %d episode(s), training MSE %.4g\n",
              static_cast<long long>(positions.pairs()), o.probe_episodes, mse);
}

int run(const Options& o) {
  auto config = prospec::core::read_checkpoint_config(o.checkpoint);
  prospec::core::apply_overrides(config, o.overrides);
  if (config.pixels()) {
    throw std::invalid_argument(
        "state runs only: the probe restores the simulator's physics state, and a pixel run's "
        "frame stack would need the frames before it too");
  }
  if (o.episodes < 1 || o.every < 1) throw std::invalid_argument("--episodes and --every >= 1");
  if (o.probe_episodes < 0 || o.probe.steps < 1) {
    throw std::invalid_argument("--probe-episodes >= 0 and --probe-steps >= 1");
  }
  const auto env_options = prospec::tools::environment_options(config);
  prospec::sim::Environment env(env_options), probe(env_options);
  prospec::core::Agent agent(config, prospec::tools::agent_spec(env.spec(), config));
  agent.load_checkpoint(o.checkpoint);
  auto* planner = agent.acting().planner();
  if (planner == nullptr) {
    throw std::invalid_argument(
        "the run has no planner: --set prospec.planner_enabled=true plans with its dynamics model");
  }
  planner->set_params(o.k.value_or(planner->candidates()), o.horizon.value_or(planner->horizon()));
  auto check_options = o.check;
  check_options.sampled = o.value_policy == "sample";
  check_options.probe_stream = kProbeStream;
  prospec::tools::PlannerCheck check(agent, probe, check_options);
  prospec::tools::PlannerCheckSummary summary;
  std::unique_ptr<prospec::tools::PositionCheck> positions;
  if (o.probe_episodes > 0) {
    if (env.spec().body_names.empty()) {
      throw std::invalid_argument("the task names no body for the probe: --probe-episodes 0");
    }
    positions = std::make_unique<prospec::tools::PositionCheck>(
        config.network.latent_dim, env.spec().control_timestep, o.probe);
    fit_position_probe(agent, env, *positions, o);
  }

  std::ofstream rows;
  if (!o.out_dir.empty()) {
    fs::create_directories(o.out_dir);
    rows.open(fs::path(o.out_dir) / "planner_check.csv");
    if (!rows) throw std::runtime_error("cannot write " + o.out_dir + "/planner_check.csv");
    rows << "episode,step,candidate,chosen,imagined_cq,real_cq,value,mean_distance,critic_q,"
            "real_return\n";
  }
  std::printf(
      "%s, %lld env steps, k = %d, t = %d, %s candidates, value: %d rollout(s) of %d agent steps "
      "with the policy %s\n",
      config.env.task.c_str(), static_cast<long long>(agent.progress().env_steps),
      planner->candidates(), planner->horizon(),
      o.deterministic ? "evaluation (candidate 0 the mean)" : "training (sampled)",
      check_options.value_rollouts, check_options.value_steps, o.value_policy.c_str());
  for (int e = 0; e < o.episodes; ++e) {
    auto ts = env.reset(o.seed * kCheckSeedOffset + uint64_t(e));
    agent.begin_evaluation_episode(agent_observation(ts, false));
    double episode_return = 0;
    for (int step = 0; !ts.last; ++step) {
      const auto result = agent.act(o.deterministic, true);
      if (result.plan && step % o.every == 0) {
        const auto s = check.score(*result.plan, env.physics_state(), ts.state, positions.get());
        summary.add(s);
        for (size_t i = 0; i < s.value.size(); ++i) {
          rows << e << ',' << step << ',' << i << ',' << (int64_t(i) == s.chosen) << ','
               << s.imagined_cq[i] << ',' << s.real_cq[i] << ',' << s.value[i] << ','
               << s.mean_distance[i] << ',' << s.critic_q[i] << ',' << s.real_return[i] << '\n';
        }
      }
      ts = env.step(result.action);
      episode_return += ts.reward;
      agent.observe_evaluation(agent_observation(ts, false));
    }
    std::printf("episode %d: return %.1f (acting with the planner)\n", e, episode_return);
  }
  if (summary.steps() == 0) throw std::runtime_error("no planned step was scored");
  const auto fields = summary.fields();
  for (const auto& [name, value] : fields) {
    if (name.size() > 3 && name.compare(name.size() - 3, 3, "_se") == 0) continue;
    std::printf("%-18s %.4g", name.c_str(), value);
    for (const auto& [other, se] : fields) {
      if (other == name + "_se") std::printf(" +- %.2g", se);
    }
    std::printf("\n");
  }
  if (!o.out_dir.empty()) {
    std::ofstream out(fs::path(o.out_dir) / "planner_check_summary.csv");
    for (size_t i = 0; i < fields.size(); ++i) out << (i ? "," : "") << fields[i].first;
    out << '\n';
    for (size_t i = 0; i < fields.size(); ++i) out << (i ? "," : "") << fields[i].second;
    out << '\n';
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"prospec_planner_check: what the planner's choices are worth, in the simulator"};
  Options o;
  app.add_option("--checkpoint", o.checkpoint, "a state run's checkpoint directory")->required();
  app.add_option("--episodes", o.episodes, "episodes to play (default 2)");
  app.add_option("--every", o.every, "score every n-th planned step (default 4)");
  app.add_option("--value-steps", o.check.value_steps,
                 "agent steps of each value rollout before the critic's bootstrap (default 100)");
  app.add_option("--value-rollouts", o.check.value_rollouts,
                 "value rollouts averaged per candidate (default 4; 1 with --value-policy mean)");
  app.add_option("--value-policy", o.value_policy,
                 "the policy in the value rollouts: sample (default) or mean (one rollout)")
      ->check(CLI::IsMember({"sample", "mean"}));
  app.add_option("--k", o.k, "planner candidates (default: the run's)");
  app.add_option("--horizon", o.horizon, "planner horizon t (default: the run's)");
  app.add_flag("--deterministic", o.deterministic,
               "plan as in evaluation (candidate 0 the policy mean) instead of as in training");
  app.add_option("--seed", o.seed, "episode seeds (default 1)");
  app.add_option("--set", o.overrides, "config override section.key=value (repeatable)");
  app.add_option("--probe-episodes", o.probe_episodes,
                 "unscored episodes to fit the position probe on first (default 2; 0: no "
                 "position error)");
  app.add_option("--probe-steps", o.probe.steps,
                 "Adam steps of batch 64 fitting the probe (default 5000)");
  app.add_option("--out", o.out_dir, "write planner_check.csv and planner_check_summary.csv here");
  CLI11_PARSE(app, argc, argv);
  // The mean policy's rollouts are all the same: one unless asked otherwise (which is refused).
  if (o.value_policy == "mean" && app.count("--value-rollouts") == 0) o.check.value_rollouts = 1;
  try {
    torch::set_num_threads(1);
    return run(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "prospec_planner_check: %s\n", prospec::core::error_text(e).c_str());
    return 1;
  }
}
