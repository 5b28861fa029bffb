#include "prospec/core/evaluation_log.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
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

namespace {

// The last data row of eval.csv (append()'s columns; a sd, min or max it does not write stays
// NaN), none when it has no row. Rows are in env-step order: append() writes them so and
// rewind() keeps a prefix.
std::optional<EvaluationRow> last_csv_row(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line, last;
  for (bool header = true; std::getline(in, line); header = false) {
    if (!header && !line.empty()) last = line;
  }
  if (last.empty()) return std::nullopt;
  std::vector<double> v;
  std::stringstream fields(last);
  for (std::string field; std::getline(fields, field, ',');)
    v.push_back(std::strtod(field.c_str(), nullptr));
  v.resize(10, std::numeric_limits<double>::quiet_NaN());
  EvaluationRow r;
  r.env_steps = static_cast<int64_t>(v[0]);
  r.protocol = {v[1], v[2], v[3], v[4]};
  r.episodes = static_cast<int>(v[5]);
  r.policy.mean = v[6];
  r.policy.sd = v[7];
  r.planner.mean = v[8];
  r.planner.sd = v[9];
  return r;
}

}  // namespace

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
  const int64_t kept = keep_csv_rows(path_, 0, [&](int64_t steps) { return steps <= env_steps; });
  last_row_ = last_csv_row(path_);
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
  last_row_ = r;
  if (plot_) plot_->draw();
}

}  // namespace prospec::core
