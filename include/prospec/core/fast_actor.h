#pragma once
// The actor (networks.h, ActorImpl) for inference on packed weights: the same tanh-squashed
// Gaussian, the noise given by the caller (drawn from the acting generator exactly as
// ActorImpl::sample draws it), so the two give the same actions to float rounding.

#include <cstdint>
#include <vector>

#include "prospec/core/dense_layer.h"

namespace prospec::core {

class FastActor {
 public:
  FastActor() = default;
  // The trunk latent -> hidden -> hidden -> 2A (ReLU between), its output split into the
  // pre-squash mean and the raw log-std, as ActorImpl builds it.
  FastActor(DenseLayer input, DenseLayer hidden, DenseLayer output, double log_std_min,
            double log_std_max);

  int64_t latent_dim() const { return input_.in(); }
  int64_t action_dim() const { return output_.out() / 2; }

  // z [rows, D] -> tanh(mean) [rows, A].
  void mean_action(const float* z, int64_t rows, float* action);
  // z [rows, D], noise [rows, A] (standard normal) -> tanh(mean + noise * std) [rows, A].
  void sample(const float* z, int64_t rows, const float* noise, float* action);
  // As sample(), for `rows` copies of one latent z [1, D], the trunk run once; with
  // `mean_first` row 0 is tanh(mean) instead and the noise covers rows 1.. only.
  void sample_repeated(const float* z, int64_t rows, const float* noise, float* action,
                       bool mean_first = false);

 private:
  // The trunk's output [rows, 2A] into out_.
  void trunk(const float* z, int64_t rows);
  // action = tanh(mu + noise * exp(log_std(raw))) from the trunk's output row `from`.
  void squash_sample(int64_t from, const float* noise, float* action) const;

  DenseLayer input_, hidden_, output_;
  float log_std_min_ = 0, log_std_half_range_ = 0;
  std::vector<float> h1_, h2_, out_;  // scratch, grown on demand
  bool backwards_ = false;            // the hidden layer's direction on the next pass
};

}  // namespace prospec::core
