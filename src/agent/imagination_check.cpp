#include "prospec/agent/imagination_check.h"

#include <cmath>
#include <stdexcept>

namespace prospec::agent {
namespace {

double mse(const Latent& a, const Latent& b) {
  if (a.size() != b.size() || a.empty())
    throw std::invalid_argument("ImaginationCheck: latents of different sizes");
  double sum = 0;
  for (size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
  return sum / a.size();
}

std::vector<float> means(const std::vector<double>& sum, const std::vector<uint32_t>& count) {
  std::vector<float> out(sum.size());
  for (size_t j = 0; j < sum.size(); ++j)
    out[j] = count[j] ? static_cast<float>(sum[j] / count[j]) : NAN;
  return out;
}

}  // namespace

ImaginationCheck::ImaginationCheck(ImagineFn imagine) : imagine_(std::move(imagine)) {}

std::vector<RealisedTrack> ImaginationCheck::record(const Point3& position, const Latent& latent,
                                                    const std::vector<double>& action,
                                                    const std::vector<Point3>* imagined) {
  std::vector<RealisedTrack> done;
  for (auto it = open_.begin(); it != open_.end();) {
    it->realised.push_back(position);
    it->latents.push_back(latent);
    if (it->realised.size() == it->imagined.size()) {
      complete(*it);
      done.push_back({std::move(it->imagined), std::move(it->realised)});
      it = open_.erase(it);
    } else {
      ++it;
    }
  }
  if (imagined && imagined->size() > 1) {
    open_.push_back({*imagined, {position}, {latent}, {}});
  }
  for (auto& check : open_) {
    if (!action.empty()) check.actions.push_back(action);
  }
  return done;
}

void ImaginationCheck::add(std::vector<double>& sum, std::vector<uint32_t>& count, size_t j,
                           double value) {
  if (sum.size() <= j) {
    sum.resize(j + 1, 0.0);
    count.resize(j + 1, 0);
  }
  sum[j] += value;
  ++count[j];
}

void ImaginationCheck::complete(const Open& check) {
  const size_t t = check.imagined.size() - 1;
  // The t actions executed from the start step on; an observation without one (the episode's
  // last) ends the segment before the check completes, so all are there.
  std::vector<Latent> predicted;
  if (check.actions.size() >= t) {
    predicted = imagine_(check.latents[0], {check.actions.begin(), check.actions.begin() + t});
  }
  std::lock_guard<std::mutex> lock(mutex_);
  for (size_t j = 1; j <= t; ++j) {
    add(position_sum_, position_n_, j - 1, distance(check.imagined[j], check.realised[j]));
    add(still_sum_, still_n_, j - 1, mse(check.latents[0], check.latents[j]));
    if (predicted.size() == t + 1)
      add(model_sum_, model_n_, j - 1, mse(predicted[j], check.latents[j]));
  }
  ++checks_;
}

void ImaginationCheck::probe_sample(const Point3& decoded, const Point3& target) {
  double sq = 0;
  for (int i = 0; i < 3; ++i) sq += (decoded[i] - target[i]) * (decoded[i] - target[i]);
  std::lock_guard<std::mutex> lock(mutex_);
  probe_sum_ += sq / 3.0;  // per target, as the probe's training MSE
  ++probe_n_;
}

ImaginationErrors ImaginationCheck::take_errors() {
  std::lock_guard<std::mutex> lock(mutex_);
  ImaginationErrors e;
  e.position = means(position_sum_, position_n_);
  e.model_latent = means(model_sum_, model_n_);
  e.still_latent = means(still_sum_, still_n_);
  e.probe = probe_n_ ? static_cast<float>(probe_sum_ / probe_n_) : NAN;
  e.checks = checks_;
  position_sum_.clear();
  position_n_.clear();
  model_sum_.clear();
  model_n_.clear();
  still_sum_.clear();
  still_n_.clear();
  probe_sum_ = 0;
  probe_n_ = 0;
  checks_ = 0;
  return e;
}

}  // namespace prospec::agent
