// FastCritic: CriticImpl::min_q on DenseLayers.
#include "prospec/core/fast_critic.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace prospec::core {

FastCritic::FastCritic(Head q1, Head q2) : heads_{std::move(q1), std::move(q2)} {
  for (const auto& head : heads_) {
    if (head[0].in() != heads_[0][0].in() || head[0].out() != head[1].in() ||
        head[1].out() != head[2].in() || head[2].out() != 1) {
      throw std::invalid_argument("FastCritic: the heads' layer sizes do not chain into one Q");
    }
  }
}

void FastCritic::min_q(const float* za, int64_t rows, float* q) {
  for (int h = 0; h < 2; ++h) {
    const auto& head = heads_[h];
    h1_.resize(static_cast<size_t>(rows * head[0].out()));
    h2_.resize(static_cast<size_t>(rows * head[1].out()));
    q_[h].resize(static_cast<size_t>(rows));
    head[0].apply(za, rows, h1_.data(), true);
    head[1].apply(h1_.data(), rows, h2_.data(), true);
    head[2].apply(h2_.data(), rows, q_[h].data(), false);
  }
  for (int64_t r = 0; r < rows; ++r) q[r] = std::min(q_[0][r], q_[1][r]);
}

}  // namespace prospec::core
