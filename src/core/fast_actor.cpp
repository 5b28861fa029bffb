// FastActor: ActorImpl's forward, mean action and reparameterised sample on DenseLayers.
#include "prospec/core/fast_actor.h"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace prospec::core {

FastActor::FastActor(DenseLayer input, DenseLayer hidden, DenseLayer output, double log_std_min,
                     double log_std_max)
    : input_(std::move(input)),
      hidden_(std::move(hidden)),
      output_(std::move(output)),
      // ActorImpl computes log_std_min + 0.5 (max - min) (tanh(raw) + 1) on float tensors: the
      // double scalars enter as floats.
      log_std_min_(static_cast<float>(log_std_min)),
      log_std_half_range_(static_cast<float>(0.5 * (log_std_max - log_std_min))) {
  if (input_.out() != hidden_.in() || hidden_.out() != output_.in() || output_.out() % 2 != 0) {
    throw std::invalid_argument("FastActor: layer sizes do not chain into [mean, log_std]");
  }
}

void FastActor::trunk(const float* z, int64_t rows) {
  h1_.resize(static_cast<size_t>(rows * input_.out()));
  h2_.resize(static_cast<size_t>(rows * hidden_.out()));
  out_.resize(static_cast<size_t>(rows * output_.out()));
  input_.apply(z, rows, h1_.data(), true);
  // The hidden layer (4 MB at Table 14) outgrows L2 and a plan runs it t+1 times in a row:
  // alternating the direction starts each pass on what the last one left in L2.
  hidden_.apply(h1_.data(), rows, h2_.data(), true, DenseLayer::Kernel::kBest, backwards_);
  backwards_ = !backwards_;
  output_.apply(h2_.data(), rows, out_.data(), false);
}

void FastActor::squash_sample(int64_t from, const float* noise, float* action) const {
  const int64_t a = action_dim();
  const float* mu = out_.data() + from * 2 * a;
  const float* raw = mu + a;
  for (int64_t i = 0; i < a; ++i) {
    const float log_std = log_std_min_ + log_std_half_range_ * (std::tanh(raw[i]) + 1.0f);
    action[i] = std::tanh(mu[i] + noise[i] * std::exp(log_std));
  }
}

void FastActor::mean_action(const float* z, int64_t rows, float* action) {
  trunk(z, rows);
  const int64_t a = action_dim();
  for (int64_t r = 0; r < rows; ++r) {
    for (int64_t i = 0; i < a; ++i) action[r * a + i] = std::tanh(out_[r * 2 * a + i]);
  }
}

void FastActor::sample(const float* z, int64_t rows, const float* noise, float* action) {
  trunk(z, rows);
  const int64_t a = action_dim();
  for (int64_t r = 0; r < rows; ++r) squash_sample(r, noise + r * a, action + r * a);
}

void FastActor::sample_repeated(const float* z, int64_t rows, const float* noise, float* action,
                                bool mean_first) {
  trunk(z, 1);
  const int64_t a = action_dim();
  int64_t r = 0;
  if (mean_first && rows > 0) {
    for (int64_t i = 0; i < a; ++i) action[i] = std::tanh(out_[i]);
    r = 1;
  }
  for (; r < rows; ++r) squash_sample(0, noise + (mean_first ? r - 1 : r) * a, action + r * a);
}

}  // namespace prospec::core
