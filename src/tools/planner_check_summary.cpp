#include "planner_check_summary.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace prospec::tools {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

int64_t argmax(const std::vector<double>& v) {
  return std::max_element(v.begin(), v.end()) - v.begin();
}

double mean_of(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
}

// Average ranks (1-based) of v; tied values share the mean of their ranks.
std::vector<double> ranks(const std::vector<double>& v) {
  std::vector<size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&v](size_t a, size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    for (size_t m = i; m <= j; ++m) r[order[m]] = 0.5 * double(i + j) + 1.0;
    i = j + 1;
  }
  return r;
}

}  // namespace

double spearman(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size() || x.size() < 2) return kNaN;
  const auto rx = ranks(x), ry = ranks(y);
  const double mx = mean_of(rx), my = mean_of(ry);
  double sxy = 0, sxx = 0, syy = 0;
  for (size_t i = 0; i < rx.size(); ++i) {
    sxy += (rx[i] - mx) * (ry[i] - my);
    sxx += (rx[i] - mx) * (rx[i] - mx);
    syy += (ry[i] - my) * (ry[i] - my);
  }
  return sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : kNaN;
}

void PlannerCheckSummary::Mean::add(double x) {
  if (!std::isfinite(x)) return;  // a correlation of constant scores says nothing
  sum += x;
  sum_sq += x * x;
  ++n;
}

double PlannerCheckSummary::Mean::mean() const { return n > 0 ? sum / double(n) : kNaN; }

double PlannerCheckSummary::Mean::standard_error() const {
  if (n < 2) return kNaN;
  const double m = mean();
  const double variance = std::max(0.0, (sum_sq - double(n) * m * m) / double(n - 1));
  return std::sqrt(variance / double(n));
}

PlannerCheckSummary::Mean& PlannerCheckSummary::mean(const std::string& name) {
  for (auto& [key, m] : means_) {
    if (key == name) return m;
  }
  return means_.emplace_back(name, Mean{}).second;
}

void PlannerCheckSummary::add(const CandidateScores& s) {
  ++steps_;
  const int64_t best_real = argmax(s.real_cq), best_value = argmax(s.value);
  const double mean_value = mean_of(s.value);
  const double max_value = *std::max_element(s.value.begin(), s.value.end());
  const double min_value = *std::min_element(s.value.begin(), s.value.end());
  mean("agree_real").add(s.chosen == best_real ? 1.0 : 0.0);
  mean("agree_value").add(s.chosen == best_value ? 1.0 : 0.0);
  mean("real_agree_value").add(best_real == best_value ? 1.0 : 0.0);
  mean("rank_real").add(spearman(s.imagined_cq, s.real_cq));
  mean("rank_value").add(spearman(s.imagined_cq, s.value));
  mean("real_rank_value").add(spearman(s.real_cq, s.value));
  mean("gain").add(s.value[s.chosen] - mean_value);
  mean("gain_vs_first").add(s.value[s.chosen] - s.value[0]);
  mean("gain_real").add(s.value[best_real] - mean_value);
  mean("gain_oracle").add(max_value - mean_value);
  mean("value_spread").add(max_value - min_value);
  mean("value_noise").add(s.value_noise);
  // NaN (left out) without distances, or when every candidate is the mean (k = 1, evaluation).
  mean("pick_distance")
      .add(s.mean_distance.empty() ? kNaN : s.mean_distance[s.chosen] / mean_of(s.mean_distance));
  // The other two pickers on the same candidates (left out where a caller gave no such scores).
  if (s.critic_q.size() == s.value.size()) {
    const double critic_pick = s.value[argmax(s.critic_q)];
    mean("gain_critic").add(critic_pick - mean_value);
    mean("critic_rank_value").add(spearman(s.critic_q, s.value));
    mean("planner_over_critic").add(s.value[s.chosen] - critic_pick);  // paired, step by step
    if (s.real_return.size() == s.value.size()) {
      mean("real_return_over_critic").add(s.value[argmax(s.real_return)] - critic_pick);
    }
  }
  if (s.real_return.size() == s.value.size()) {
    mean("gain_real_return").add(s.value[argmax(s.real_return)] - mean_value);
    mean("real_return_rank_value").add(spearman(s.real_return, s.value));
  }
  for (size_t h = 0; h < s.latent_mse.size(); ++h) {
    mean("latent_mse_h" + std::to_string(h + 1)).add(s.latent_mse[h]);
    mean("still_mse_h" + std::to_string(h + 1)).add(s.still_mse[h]);
  }
  for (size_t h = 0; h < s.position_error.size(); ++h) {
    mean("position_error_h" + std::to_string(h + 1)).add(s.position_error[h]);
    mean("probe_position_error_h" + std::to_string(h + 1)).add(s.probe_position_error[h]);
  }
  if (!s.position_error.empty()) mean("probe_mse").add(s.probe_mse);
  planner_cq_error_ = std::max(planner_cq_error_, s.planner_cq_error);
  restore_error_ = std::max(restore_error_, s.restore_error);
}

std::vector<std::pair<std::string, double>> PlannerCheckSummary::fields() const {
  std::vector<std::pair<std::string, double>> out{{"steps", double(steps_)}};
  for (const auto& [key, m] : means_) {
    out.emplace_back(key, m.mean());
    out.emplace_back(key + "_se", m.standard_error());
  }
  out.emplace_back("planner_cq_error", planner_cq_error_);
  out.emplace_back("restore_error", restore_error_);
  return out;
}

}  // namespace prospec::tools
