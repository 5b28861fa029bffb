#include "prospec/core/evaluation_log.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "prospec/core/csv_rows.h"

namespace prospec::core {

ReturnSummary ReturnSummary::of(const std::vector<double>& returns) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  if (returns.empty()) return {kNaN, kNaN, kNaN, kNaN};
  const double n = static_cast<double>(returns.size());
  const double mean = std::accumulate(returns.begin(), returns.end(), 0.0) / n;
  double var = 0;
  for (double x : returns) var += (x - mean) * (x - mean);
  const auto [lo, hi] = std::minmax_element(returns.begin(), returns.end());
  return {mean, std::sqrt(var / n), *lo, *hi};
}

EvaluationLog::EvaluationLog(const std::filesystem::path& dir, const Config& config)
    : path_(dir / "eval.csv") {
  if (config.train.plot_eval_curve) {
    const std::string title = config.env.task + " (" + config.env.observation + "), seed " +
                              std::to_string(config.system.seed) + ": evaluation return";
    plot_ =
        std::make_unique<CurvePlot>(path_, dir / "eval.png", title, config.prospec.planner_enabled,
                                    config.train.total_env_steps);
  }
  open();
}

void EvaluationLog::open() {
  const bool exists = std::filesystem::exists(path_);
  out_.open(path_, std::ios::app);
  if (!out_) throw std::runtime_error("cannot write " + path_.string());
  if (!exists)
    out_ << "env_steps,mean_return,std_return,min_return,max_return,episodes,"
            "policy_mean_return,policy_std_return,planner_mean_return,planner_std_return\n"
         << std::flush;
}

int64_t EvaluationLog::rewind(int64_t env_steps) {
  out_.close();
  last_env_steps_.reset();
  const int64_t kept = keep_csv_rows(path_, 0, [&](int64_t steps) {
    if (steps > env_steps) return false;
    last_env_steps_ = std::max(last_env_steps_.value_or(steps), steps);
    return true;
  });
  open();
  if (plot_ && kept > 0) {
    plot_->draw();
  } else if (plot_) {
    plot_->erase();  // nothing left to draw: no stale picture
  }
  return kept;
}

void EvaluationLog::append(const EvaluationRow& r) {
  out_ << r.env_steps << ',' << r.protocol.mean << ',' << r.protocol.sd << ',' << r.protocol.lo
       << ',' << r.protocol.hi << ',' << r.episodes << ',' << r.policy.mean << ',' << r.policy.sd
       << ',' << r.planner.mean << ',' << r.planner.sd << '\n'
       << std::flush;
  last_env_steps_ = r.env_steps;
  if (plot_) plot_->draw();
}

}  // namespace prospec::core
