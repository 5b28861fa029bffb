#include "prospec/sim/tolerance.h"

#include <cmath>
#include <stdexcept>

namespace prospec::sim {
namespace {

void validate(const ToleranceOptions& o) {
  if (!(o.lower <= o.upper)) throw std::invalid_argument("tolerance: lower bound > upper bound");
  if (!(o.margin >= 0)) throw std::invalid_argument("tolerance: margin must be >= 0");
  const bool gaussian = o.sigmoid == Sigmoid::kGaussian;
  const bool ok = gaussian ? (o.value_at_margin > 0 && o.value_at_margin < 1)
                           : (o.value_at_margin >= 0 && o.value_at_margin < 1);
  if (!ok) throw std::invalid_argument("tolerance: value_at_margin out of range");
}

// d: distance outside the bounds in units of the margin (> 0).
double sigmoid_value(double d, Sigmoid sigmoid, double v) {
  switch (sigmoid) {
    case Sigmoid::kGaussian:
      return std::pow(v, d * d);
    case Sigmoid::kLinear: {
      const double s = d * (1 - v);
      return std::abs(s) < 1 ? 1 - s : 0.0;
    }
    case Sigmoid::kQuadratic: {
      const double s = d * std::sqrt(1 - v);
      return std::abs(s) < 1 ? 1 - s * s : 0.0;
    }
  }
  return 0.0;
}

}  // namespace

double tolerance(double x, const ToleranceOptions& options) {
  validate(options);
  if (x >= options.lower && x <= options.upper) return 1.0;
  if (options.margin == 0) return 0.0;
  const double distance = x < options.lower ? options.lower - x : x - options.upper;
  return sigmoid_value(distance / options.margin, options.sigmoid, options.value_at_margin);
}

}  // namespace prospec::sim
