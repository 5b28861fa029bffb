#pragma once
// The twin-Q critic (networks.h, CriticImpl) for inference on packed weights: min(Q1, Q2) of
// (latent ++ action) rows, as CriticImpl::min_q computes it, to float rounding.

#include <array>
#include <cstdint>
#include <vector>

#include "prospec/core/dense_layer.h"

namespace prospec::core {

class FastCritic {
 public:
  // One head: (D + A) -> hidden -> hidden -> 1, ReLU between.
  using Head = std::array<DenseLayer, 3>;

  FastCritic() = default;
  FastCritic(Head q1, Head q2);

  int64_t input_dim() const { return heads_[0][0].in(); }

  // za [rows, D + A] -> min(Q1, Q2) [rows].
  void min_q(const float* za, int64_t rows, float* q);

 private:
  std::array<Head, 2> heads_;
  std::vector<float> h1_, h2_, q_[2];  // scratch, grown on demand
};

}  // namespace prospec::core
