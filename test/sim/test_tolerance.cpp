// tolerance() against values worked out by hand from its definition (dmc_tasks.md).
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "prospec/sim/tolerance.h"

namespace prospec::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Tolerance, OneInsideTheBounds) {
  EXPECT_EQ(tolerance(1.5, {1, 2, 0.5}), 1.0);
  EXPECT_EQ(tolerance(1.0, {1, 2, 0.5}), 1.0);  // bounds are inclusive
  EXPECT_EQ(tolerance(100, {1.2, kInf, 0.6}), 1.0);
}

TEST(Tolerance, ZeroMarginIsAnIndicator) {
  EXPECT_EQ(tolerance(2.01, {1, 2, 0}), 0.0);
  EXPECT_EQ(tolerance(0.99, {1, 2, 0}), 0.0);
}

TEST(Tolerance, Gaussian) {
  // value_at_margin ** (d * d) with d = distance / margin.
  const ToleranceOptions o{1, kInf, 1, Sigmoid::kGaussian, 0.1};
  EXPECT_NEAR(tolerance(0.0, o), 0.1, 1e-12);          // d = 1
  EXPECT_NEAR(tolerance(-1.0, o), 1e-4, 1e-15);        // d = 2: 0.1^4
  EXPECT_NEAR(tolerance(0.5, o), 0.5623413252, 1e-9);  // d = 0.5: 0.1^0.25
  // Symmetric around two-sided bounds: 3 is one margin above upper = 2.
  EXPECT_NEAR(tolerance(3.0, {0, 2, 1}), 0.1, 1e-12);
}

TEST(Tolerance, Linear) {
  // s = d * (1 - v), 1 - s while |s| < 1.
  const ToleranceOptions o{1, kInf, 0.5, Sigmoid::kLinear, 0.5};
  EXPECT_NEAR(tolerance(0.75, o), 0.75, 1e-12);  // d = 0.5, s = 0.25
  EXPECT_NEAR(tolerance(0.5, o), 0.5, 1e-12);    // d = 1, s = 0.5
  EXPECT_EQ(tolerance(0.0, o), 0.0);             // d = 2, s = 1: not < 1
  EXPECT_EQ(tolerance(-3.0, o), 0.0);
}

TEST(Tolerance, Quadratic) {
  // s = d * sqrt(1 - v), 1 - s^2 while |s| < 1; v = 0 as cartpole's small_control.
  const ToleranceOptions o{0, 0, 1, Sigmoid::kQuadratic, 0.0};
  EXPECT_NEAR(tolerance(0.5, o), 0.75, 1e-12);
  EXPECT_NEAR(tolerance(-0.5, o), 0.75, 1e-12);
  EXPECT_EQ(tolerance(1.0, o), 0.0);
  // v = 0.75: sqrt(0.25) = 0.5, d = 1 -> s = 0.5 -> 0.75 = value_at_margin.
  EXPECT_NEAR(tolerance(1.0, {0, 0, 1, Sigmoid::kQuadratic, 0.75}), 0.75, 1e-12);
}

TEST(Tolerance, BadOptionsThrow) {
  EXPECT_THROW(tolerance(0, {2, 1, 1}), std::invalid_argument);
  EXPECT_THROW(tolerance(0, {0, 1, -1}), std::invalid_argument);
  EXPECT_THROW(tolerance(0, {0, 1, 1, Sigmoid::kGaussian, 0.0}), std::invalid_argument);
  EXPECT_THROW(tolerance(0, {0, 1, 1, Sigmoid::kLinear, 1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace prospec::sim
