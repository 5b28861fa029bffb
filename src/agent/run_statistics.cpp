#include "prospec/agent/run_statistics.h"

#include <cmath>
#include <limits>

namespace prospec::agent {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

RunStatistics::RunStatistics(const std::string& csv_path, bool protocol_plans)
    : protocol_plans_(protocol_plans),
      probe_loss_(kNaN),
      last_eval_(kNaN),
      last_eval_policy_(kNaN),
      last_eval_planner_(kNaN),
      csv_(std::make_unique<TrainingStatsCsv>(csv_path)) {}

void RunStatistics::set_steps(uint64_t agent_steps, uint64_t env_steps, double stamp) {
  std::lock_guard<std::mutex> lock(mutex_);
  agent_steps_ = agent_steps;
  env_steps_ = env_steps;
  stamp_ = stamp;
}

void RunStatistics::learner_update(const std::map<std::string, double>& losses, double probe_loss) {
  std::lock_guard<std::mutex> lock(mutex_);
  // Per key: the actor and temperature update only every sac.actor_update_every_updates
  // updates, so an update without them keeps their latest values.
  for (const auto& [key, value] : losses) losses_[key] = value;
  if (!std::isnan(probe_loss)) probe_loss_ = probe_loss;
}

void RunStatistics::training_episode(double episode_return) {
  std::lock_guard<std::mutex> lock(mutex_);
  returns_.push_back(episode_return);
  ++episodes_;
}

std::optional<core::EvaluationRow> RunStatistics::evaluation_episode(bool with_planner,
                                                                     double episode_return,
                                                                     bool evaluation_done) {
  std::lock_guard<std::mutex> lock(mutex_);
  eval_batch_[with_planner ? 1 : 0].push_back(episode_return);
  eval_returns_.push_back(episode_return);
  if (!evaluation_done) return std::nullopt;
  core::EvaluationRow row;
  row.policy = core::ReturnSummary::of(eval_batch_[0]);
  row.planner = core::ReturnSummary::of(eval_batch_[1]);
  row.protocol = protocol_plans_ ? row.planner : row.policy;
  row.episodes = static_cast<int>(eval_batch_[protocol_plans_ ? 1 : 0].size());
  last_eval_policy_ = row.policy.mean;
  last_eval_planner_ = row.planner.mean;
  last_eval_ = row.protocol.mean;
  eval_batch_[0].clear();
  eval_batch_[1].clear();
  return row;
}

void RunStatistics::abandon_evaluation() {
  std::lock_guard<std::mutex> lock(mutex_);
  eval_batch_[0].clear();
  eval_batch_[1].clear();
}

void RunStatistics::acted(const std::vector<double>& cq, double act_ms) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!cq.empty()) last_cq_ = cq;
  last_act_ms_ = act_ms;
}

TrainingStatsRecord RunStatistics::report(uint64_t updates, const ImaginationErrors& errors,
                                          bool log_csv) {
  std::lock_guard<std::mutex> lock(mutex_);
  TrainingStatsRecord r;
  r.sim_time = stamp_;
  r.env_steps = env_steps_;
  r.agent_steps = agent_steps_;
  r.updates = updates;
  r.episode = static_cast<uint32_t>(episodes_);
  r.episode_return = returns_.empty() ? NAN : static_cast<float>(returns_.back());
  r.eval_return = static_cast<float>(last_eval_);
  r.eval_return_policy = static_cast<float>(last_eval_policy_);
  r.eval_return_planner = static_cast<float>(last_eval_planner_);
  auto loss = [this](const char* key) {
    auto it = losses_.find(key);
    return it == losses_.end() ? NAN : static_cast<float>(it->second);
  };
  r.critic_loss = loss("critic_loss");
  r.actor_loss = loss("actor_loss");
  r.alpha_loss = loss("alpha_loss");
  r.prediction_loss = loss("prospec/pred_loss");
  r.cycle_loss = loss("prospec/cycle_loss");
  r.temperature = loss("alpha");
  r.probe_loss = static_cast<float>(probe_loss_);
  const double seconds = std::chrono::duration<double>(Clock::now() - report_time_).count();
  if (seconds > 0) {
    r.updates_per_second = static_cast<float>((updates - report_updates_) / seconds);
    r.agent_steps_per_second = static_cast<float>((agent_steps_ - report_steps_) / seconds);
  }
  report_time_ = Clock::now();
  report_updates_ = updates;
  report_steps_ = agent_steps_;
  r.planner_latency_ms = static_cast<float>(last_act_ms_);
  r.candidate_cq.assign(last_cq_.begin(), last_cq_.end());
  r.imagined_position_error = errors.position;
  r.model_latent_error = errors.model_latent;
  r.still_latent_error = errors.still_latent;
  r.probe_heldout_error = errors.probe;
  r.imagination_checks = errors.checks;
  if (log_csv) csv_->write(r);
  return r;
}

std::vector<double> RunStatistics::episode_returns() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return returns_;
}

size_t RunStatistics::training_episodes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return returns_.size();
}

void RunStatistics::set_last_evaluation(const std::optional<core::EvaluationRow>& last) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto none = core::ReturnSummary::of({});
  last_eval_ = (last ? last->protocol : none).mean;
  last_eval_policy_ = (last ? last->policy : none).mean;
  last_eval_planner_ = (last ? last->planner : none).mean;
}

std::vector<double> RunStatistics::evaluation_returns() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return eval_returns_;
}

double RunStatistics::last_evaluation_return() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_eval_;
}

uint64_t RunStatistics::agent_steps() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return agent_steps_;
}

}  // namespace prospec::agent
