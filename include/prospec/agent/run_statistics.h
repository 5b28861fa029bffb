// The runtime's statistics: episode and evaluation returns, the learner's latest losses, the
// planner's latest CQ values and latency, step counters, and rates between reports; report()
// turns them into one TrainingStatsRecord (and a CSV row). Any thread; one mutex guards it all.
// No torch.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "prospec/agent/imagination_check.h"
#include "prospec/agent/training_stats.h"
#include "prospec/core/evaluation_log.h"

namespace prospec::agent {

class RunStatistics {
 public:
  // `csv_path`: where report(.., true) appends; `protocol_plans`: which mode's mean is the
  // evaluation's headline figure (train.eval_with_planner).
  RunStatistics(const std::string& csv_path, bool protocol_plans);

  // The counters after the observation stamped `stamp` (reported together, so that a report
  // never pairs one observation's stamp with the next one's counts).
  void set_steps(uint64_t agent_steps, uint64_t env_steps, double stamp);
  // The losses of the learner's latest update (each key keeps its latest value); `probe_loss`
  // NaN when the probe did not train.
  void learner_update(const std::map<std::string, double>& losses, double probe_loss);
  void training_episode(double episode_return);
  // One evaluation episode's return; `evaluation_done`: it was the evaluation's last episode,
  // whose means (per mode, and the protocol's) are then the latest evaluation's figures, and
  // which returns the evaluation's row (env_steps left 0 for the caller).
  std::optional<core::EvaluationRow> evaluation_episode(bool with_planner, double episode_return,
                                                        bool evaluation_done);
  // The evaluation in progress will not finish (a checkpoint was loaded): its returns so far
  // are dropped, not mixed into the next one's.
  void abandon_evaluation();
  // The latest evaluation is `last` (eval.csv's last row kept by a resume or a load; none: NaN
  // until the next one finishes).
  void set_last_evaluation(const std::optional<core::EvaluationRow>& last);
  // The acting copy planned (`cq` of its candidates, may be empty) and took `act_ms`.
  void acted(const std::vector<double>& cq, double act_ms);

  // The record of this moment with the imagination errors averaged since the last report.
  TrainingStatsRecord report(uint64_t updates, const ImaginationErrors& errors, bool log_csv);
  std::vector<double> episode_returns() const;
  std::vector<double> evaluation_returns() const;
  // The protocol's mean of the latest finished evaluation (eval.csv's last mean_return), NaN
  // before the first: what the progress line calls "last eval", as prospec_train's does.
  double last_evaluation_return() const;
  size_t training_episodes() const;  // episode_returns().size(), without the copy
  uint64_t agent_steps() const;

 private:
  using Clock = std::chrono::steady_clock;
  mutable std::mutex mutex_;
  bool protocol_plans_;
  std::map<std::string, double> losses_;
  double probe_loss_;
  std::vector<double> returns_, eval_returns_;
  std::vector<double> eval_batch_[2];  // the running evaluation's returns: [0] policy, [1] planner
  double last_eval_, last_eval_policy_, last_eval_planner_;
  std::vector<double> last_cq_;
  double last_act_ms_ = 0;
  uint64_t agent_steps_ = 0, env_steps_ = 0, episodes_ = 0;
  double stamp_ = 0;
  uint64_t report_steps_ = 0, report_updates_ = 0;
  Clock::time_point report_time_ = Clock::now();
  std::unique_ptr<TrainingStatsCsv> csv_;
};

}  // namespace prospec::agent
