// The DeepMind Control Suite's shaped-reward helper: 1 inside [lower, upper], decaying outside
// over `margin` to `value_at_margin` (at distance = margin) with the chosen sigmoid.
#pragma once

namespace prospec::sim {

enum class Sigmoid { kGaussian, kLinear, kQuadratic };

struct ToleranceOptions {
  double lower = 0, upper = 0;  // bounds; use +-infinity for one-sided
  double margin = 0;            // 0: a hard indicator of the bounds
  Sigmoid sigmoid = Sigmoid::kGaussian;
  double value_at_margin = 0.1;
};

// Throws std::invalid_argument when lower > upper, margin < 0 or value_at_margin is outside
// [0, 1) (gaussian needs (0, 1)).
double tolerance(double x, const ToleranceOptions& options);

}  // namespace prospec::sim
