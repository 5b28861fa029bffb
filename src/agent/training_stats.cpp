#include "prospec/agent/training_stats.h"

#include <filesystem>
#include <stdexcept>

namespace prospec::agent {

TrainingStatsCsv::TrainingStatsCsv(const std::string& path) : path_(path) {
  const bool fresh = !std::filesystem::exists(path) || std::filesystem::file_size(path) == 0;
  out_.open(path, std::ios::app);
  if (!out_) throw std::runtime_error("cannot open the statistics file '" + path + "'");
  if (fresh) {
    out_ << "sim_time,env_steps,agent_steps,updates,episode,episode_return,eval_return,"
            "eval_return_policy,eval_return_planner,"
            "critic_loss,actor_loss,alpha_loss,prediction_loss,cycle_loss,temperature,"
            "probe_loss,updates_per_second,agent_steps_per_second,planner_latency_ms,"
            "candidate_cq,imagined_position_error,model_latent_error,still_latent_error,"
            "probe_heldout_error,imagination_checks\n";
  }
}

void TrainingStatsCsv::write(const TrainingStatsRecord& r) {
  out_ << r.sim_time << ',' << r.env_steps << ',' << r.agent_steps << ',' << r.updates << ','
       << r.episode << ',' << r.episode_return << ',' << r.eval_return << ','
       << r.eval_return_policy << ',' << r.eval_return_planner << ',' << r.critic_loss << ','
       << r.actor_loss << ',' << r.alpha_loss << ',' << r.prediction_loss << ',' << r.cycle_loss
       << ',' << r.temperature << ',' << r.probe_loss << ',' << r.updates_per_second << ','
       << r.agent_steps_per_second << ',' << r.planner_latency_ms << ',';
  // Vectors: values separated by ';' inside one column.
  auto list = [this](const std::vector<float>& values) {
    for (size_t i = 0; i < values.size(); ++i) out_ << (i ? ";" : "") << values[i];
  };
  list(r.candidate_cq);
  out_ << ',';
  list(r.imagined_position_error);
  out_ << ',';
  list(r.model_latent_error);
  out_ << ',';
  list(r.still_latent_error);
  out_ << ',' << r.probe_heldout_error << ',' << r.imagination_checks << '\n';
  out_.flush();
}

}  // namespace prospec::agent
