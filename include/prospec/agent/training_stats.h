// The agent's training statistics (what prospec/TrainingStats carries) and their CSV log in the
// run directory: one header line, then one row per report. No ROS, no torch.
#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace prospec::agent {

struct TrainingStatsRecord {
  double sim_time = 0;
  uint64_t env_steps = 0, agent_steps = 0, updates = 0;
  uint32_t episode = 0;
  float episode_return = 0;  // last finished training episode
  float eval_return = 0;     // mean of the last evaluation (NaN before the first), protocol mode
  float eval_return_policy = 0, eval_return_planner = 0;  // the same evaluation, each mode
  float critic_loss = 0, actor_loss = 0, alpha_loss = 0, prediction_loss = 0, cycle_loss = 0;
  float temperature = 0, probe_loss = 0;
  float updates_per_second = 0, agent_steps_per_second = 0, planner_latency_ms = 0;
  std::vector<float> candidate_cq;
  // Imagination against what followed (imagination_check.h), averaged since the last report,
  // per horizon step j = 1..t: imagined vs true probe-body position (m), the dynamics model's
  // latent MSE under the executed actions, and the "nothing changes" latent MSE beside it.
  std::vector<float> imagined_position_error, model_latent_error, still_latent_error;
  float probe_heldout_error = 0;  // the probe's MSE on real latents it has not trained on
  uint32_t imagination_checks = 0;
};

class TrainingStatsCsv {
 public:
  // Appends to `path` (creating it with a header when new). Throws std::runtime_error when the
  // file cannot be opened.
  explicit TrainingStatsCsv(const std::string& path);
  void write(const TrainingStatsRecord& record);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::ofstream out_;
};

}  // namespace prospec::agent
