// A run's evaluations: <run dir>/eval.csv, one row per evaluation, written the same way by
// prospec_train and by the ROS agent, and its curve <run dir>/eval.png (CurvePlot) redrawn after
// each row. Not thread-safe: one thread (the trainer's, the runtime's acting thread) owns it.
// No torch.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "prospec/core/config.h"
#include "prospec/core/curve_plot.h"

namespace prospec::core {

// The returns of one mode's evaluation episodes.
struct ReturnSummary {
  double mean, sd, lo, hi;  // sd over the n episodes (not n - 1): a description, no estimate
  static ReturnSummary of(const std::vector<double>& returns);  // NaNs for no episodes
};

struct EvaluationRow {
  int64_t env_steps = 0;                           // training env steps when the evaluation ran
  int episodes = 0;                                // episodes per mode
  ReturnSummary protocol = ReturnSummary::of({});  // the protocol's mode (train.eval_with_planner)
  ReturnSummary policy = ReturnSummary::of({});    // the policy mean, planner off
  ReturnSummary planner = ReturnSummary::of({});   // planner acting (NaN: the planner is off)
};

class EvaluationLog {
 public:
  // Appends to <dir>/eval.csv (the header first when the file is new). With
  // train.plot_eval_curve, <dir>/eval.png is redrawn after each row (the planner's curve too
  // when prospec.planner_enabled), titled with the run's task, observations and seed (the
  // episodes per point are eval.csv's `episodes`: the ROS agent's options may set them).
  EvaluationLog(const std::filesystem::path& dir, const Config& config);
  // Drops the rows after `env_steps` (a run resumed from, or loaded, a checkpoint of that many
  // env steps goes on from there: what was evaluated later is no longer this run's past).
  // Returns the rows kept.
  int64_t rewind(int64_t env_steps);
  // One evaluation: its row, flushed, then the curve.
  void append(const EvaluationRow& row);
  // The last row this log kept (rewind, read back from eval.csv) or appended; none before
  // either. A resumed run's progress line starts from its means, not from NaN.
  const std::optional<EvaluationRow>& last_row() const { return last_row_; }
  std::optional<int64_t> last_env_steps() const {
    return last_row_ ? std::optional<int64_t>(last_row_->env_steps) : std::nullopt;
  }

 private:
  void open();
  std::filesystem::path path_;
  std::ofstream out_;
  std::unique_ptr<CurvePlot> plot_;  // null: no picture
  std::optional<EvaluationRow> last_row_;
};

}  // namespace prospec::core
