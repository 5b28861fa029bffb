#include "planner_check.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace prospec::tools {
namespace {

std::vector<double> to_vector(const torch::Tensor& t) {
  const auto c = t.to(torch::kCPU, torch::kFloat64).contiguous();
  return {c.data_ptr<double>(), c.data_ptr<double>() + c.numel()};
}

}  // namespace

Point3 body_position(const sim::Environment& env) {
  const auto& names = env.spec().body_names;
  if (names.empty()) return {};
  for (const auto& pose : env.body_poses()) {
    if (pose.name == names[0]) return pose.position;
  }
  throw std::logic_error("the simulator's first body '" + names[0] + "' has no pose");
}

PlannerCheck::PlannerCheck(core::Agent& agent, sim::Environment& probe, const Options& options)
    : agent_(agent), probe_(probe), options_(options) {
  if (options.value_steps < 1 || options.value_rollouts < 1) {
    throw std::invalid_argument("PlannerCheck: value_steps and value_rollouts must be >= 1");
  }
  if (!options.sampled && options.value_rollouts > 1) {
    throw std::invalid_argument(
        "PlannerCheck: rollouts of the policy mean are all the same: one, or sampled ones");
  }
  const auto* planner = agent.acting().planner();
  if (planner == nullptr) {
    throw std::invalid_argument("PlannerCheck: the agent has no planner (prospec.planner_enabled)");
  }
  planner_discount_ = planner->discount();
  discount_ = agent.config().sac.discount;
}

CandidateScores PlannerCheck::score(const core::PlanResult& plan,
                                    const std::vector<double>& physics_state,
                                    const std::vector<float>& observation,
                                    PositionCheck* positions) {
  torch::NoGradGuard no_grad;
  const int64_t k = plan.cq.size(0), steps = plan.latents.size(1);
  CandidateScores s;
  s.chosen = plan.best;
  const auto planner_cq = to_vector(plan.cq);
  const auto z0 = plan.latents.select(1, 0).slice(0, 0, 1);  // [1, D]: every candidate's start
  const auto mean_action = agent_.learner().actor()->mean_action(z0);
  s.mean_distance = to_vector((plan.actions.select(1, 0) - mean_action).norm(2, 1));
  double noise = 0;
  s.latent_mse.assign(steps - 1, 0.0);
  s.still_mse.assign(steps - 1, 0.0);
  std::vector<int> counts(steps - 1, 0);
  const bool measure_positions = positions != nullptr && positions->fitted();
  if (measure_positions) {
    s.position_error.assign(steps - 1, 0.0);
    s.probe_position_error.assign(steps - 1, 0.0);
  }
  double probe_mse = 0;
  int probe_mse_count = 0;
  for (int64_t i = 0; i < k; ++i) {
    // The imagined CQ again, with the learner's critic (the planner may have used the packed
    // copy of the same weights): the real CQ below uses the same critic, so the two differ only
    // by the latents.
    double cq = 0;
    for (int64_t j = 0; j < steps; ++j) {
      cq += std::pow(planner_discount_, j) * min_q(plan.latents[i][j], plan.actions[i][j]);
    }
    s.imagined_cq.push_back(cq);
    s.planner_cq_error = std::max(s.planner_cq_error, std::abs(cq - planner_cq[i]));
    s.restore_error = std::max(s.restore_error, restore(physics_state, observation));
    // The same actions in the restored simulator: the real CQ, and each step's imagined latent
    // (and z_0, "nothing changes") against the real one.
    const auto rollout = real_rollout(plan.actions[i]);
    const auto& real = rollout.latents;
    double real_cq = 0;
    for (size_t j = 0; j < real.size(); ++j) {
      real_cq += std::pow(planner_discount_, j) * min_q(real[j], plan.actions[i][j]);
      if (j == 0) continue;
      const auto z = real[j].reshape({-1}).to(torch::kFloat64);
      s.latent_mse[j - 1] +=
          (plan.latents[i][j].to(torch::kFloat64) - z).pow(2).mean().item<double>();
      s.still_mse[j - 1] +=
          (plan.latents[i][0].to(torch::kFloat64) - z).pow(2).mean().item<double>();
      ++counts[j - 1];
    }
    if (measure_positions && real.size() > 1) {
      const auto e = positions->measure(plan.latents[i], real, rollout.positions);
      for (size_t h = 0; h < e.imagined.size(); ++h) {
        s.position_error[h] += e.imagined[h];
        s.probe_position_error[h] += e.real[h];
      }
      probe_mse += e.probe_mse;
      ++probe_mse_count;
    }
    double real_return = 0;
    for (size_t j = 0; j < rollout.rewards.size(); ++j) {
      real_return += std::pow(planner_discount_, j) * rollout.rewards[j];
    }
    if (rollout.complete) {  // bootstrapped at z_t; not after a terminal or unstable step
      const size_t t = real.size() - 1;
      real_return += std::pow(planner_discount_, t) * min_q(real[t], plan.actions[i][t]);
    }
    s.real_return.push_back(real_return);
    s.critic_q.push_back(min_q(plan.latents[i][0], plan.actions[i][0]));
    s.real_cq.push_back(real_cq);
    std::vector<double> values;
    for (int r = 0; r < options_.value_rollouts; ++r) {
      restore(physics_state, observation);
      values.push_back(value(plan.actions[i][0]));
    }
    const double n = double(values.size());
    const double mean = std::accumulate(values.begin(), values.end(), 0.0) / n;
    double squares = 0;
    for (double v : values) squares += (v - mean) * (v - mean);
    s.value.push_back(mean);
    noise += values.size() > 1 ? std::sqrt(squares / (n - 1) / n) : NAN;
  }
  s.value_noise = noise / double(k);
  for (size_t h = 0; h < counts.size(); ++h) {
    s.latent_mse[h] = counts[h] ? s.latent_mse[h] / counts[h] : NAN;
    s.still_mse[h] = counts[h] ? s.still_mse[h] / counts[h] : NAN;
    if (measure_positions) {  // the same candidates as the latent MSE's at each step
      s.position_error[h] = counts[h] ? s.position_error[h] / counts[h] : NAN;
      s.probe_position_error[h] = counts[h] ? s.probe_position_error[h] / counts[h] : NAN;
    }
  }
  if (probe_mse_count > 0) s.probe_mse = probe_mse / probe_mse_count;
  return s;
}

double PlannerCheck::restore(const std::vector<double>& physics_state,
                             const std::vector<float>& observation) {
  probe_.reset();  // a fresh episode: the time limit never cuts a rollout short
  probe_.set_physics_state(physics_state);
  const auto obs = probe_.current_observation();
  double error = obs.size() == observation.size() ? 0.0 : INFINITY;
  for (size_t i = 0; i < std::min(obs.size(), observation.size()); ++i) {
    error = std::max(error, std::abs(double(obs[i]) - double(observation[i])));
  }
  agent_.begin_evaluation_episode({{}, obs, {}}, options_.probe_stream);
  return error;
}

double PlannerCheck::min_q(const torch::Tensor& z, const torch::Tensor& action) {
  auto& critic = *agent_.learner().critic();
  return critic.min_q(z.unsqueeze(0), action.unsqueeze(0).to(z.device(), z.scalar_type()))
      .item<double>();
}

PlannerCheck::RealRollout PlannerCheck::real_rollout(const torch::Tensor& actions) {
  RealRollout rollout;
  for (int64_t j = 0; j < actions.size(0); ++j) {
    if (j == 0) rollout.positions.push_back(body_position(probe_));
    if (j > 0) {
      const auto ts = probe_.step(to_vector(actions[j - 1]));
      rollout.rewards.push_back(ts.reward);
      rollout.positions.push_back(ts.body_positions.empty() ? Point3{} : ts.body_positions[0]);
      agent_.observe_evaluation({{}, ts.state, {}}, options_.probe_stream);
      if (ts.last) break;  // the task ended (or went unstable): nothing to score after it
    }
    rollout.latents.push_back(agent_.latent_now(options_.probe_stream));
  }
  rollout.complete = int64_t(rollout.latents.size()) == actions.size(0);
  return rollout;
}

double PlannerCheck::value(const torch::Tensor& first_action) {
  double total = 0;
  auto action = to_vector(first_action);
  int h = 0;
  while (h < options_.value_steps) {
    if (h > 0) action = agent_.act(!options_.sampled, false, options_.probe_stream).action;
    const auto ts = probe_.step(action);
    total += std::pow(discount_, h) * ts.reward;
    agent_.observe_evaluation({{}, ts.state, {}}, options_.probe_stream);
    ++h;
    if (ts.terminal) return total;  // no value after a terminal state
    if (ts.last) break;             // time limit or unstable: bootstrap from here
  }
  // The bootstrap: minQ at the policy mean's action (one number, not a draw).
  const auto z = agent_.latent_now(options_.probe_stream);
  const auto a =
      torch::tensor(agent_.act(true, false, options_.probe_stream).action, torch::kFloat64);
  return total + std::pow(discount_, h) * min_q(z, a);
}

}  // namespace prospec::tools
