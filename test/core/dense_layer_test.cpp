// DenseLayer: both kernels against a double-precision reference over the sizes the packing must
// get right (outputs not a multiple of 16, groups of 1 to 4 panels, row blocks of 1 to 6 and
// more), ReLU, and NaN passing through it as through torch's.
#include "prospec/core/dense_layer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

namespace prospec::core {
namespace {

std::vector<float> normal(size_t n, std::mt19937& gen) {
  std::normal_distribution<float> draw;
  std::vector<float> v(n);
  for (auto& x : v) x = draw(gen);
  return v;
}

TEST(DenseLayerTest, BothKernelsMatchADoublePrecisionReference) {
  std::mt19937 gen(7);
  for (int64_t in : {1, 5, 50, 56, 300}) {
    for (int64_t out : {1, 12, 16, 17, 64, 65, 100, 257}) {
      const auto w = normal(in * out, gen), b = normal(out, gen);
      const DenseLayer layer(w.data(), b.data(), in, out);
      ASSERT_EQ(layer.in(), in);
      ASSERT_EQ(layer.out(), out);
      for (int64_t rows : {1, 3, 6, 7, 13, 21}) {
        const auto x = normal(rows * in, gen);
        for (bool relu : {false, true}) {
          for (auto [kernel, backwards] : {std::pair{DenseLayer::Kernel::kBest, false},
                                           {DenseLayer::Kernel::kBest, true},
                                           {DenseLayer::Kernel::kPortable, false},
                                           {DenseLayer::Kernel::kPortable, true}}) {
            // The sentinel after the last row catches a write past the end.
            std::vector<float> y(rows * out + 1, 12345.0f);
            layer.apply(x.data(), rows, y.data(), relu, kernel, backwards);
            EXPECT_EQ(y.back(), 12345.0f);
            for (int64_t r = 0; r < rows; ++r) {
              for (int64_t o = 0; o < out; ++o) {
                double expected = b[o], magnitude = std::abs(b[o]);
                for (int64_t i = 0; i < in; ++i) {
                  expected += static_cast<double>(x[r * in + i]) * w[o * in + i];
                  magnitude += std::abs(static_cast<double>(x[r * in + i]) * w[o * in + i]);
                }
                if (relu) expected = std::max(expected, 0.0);
                ASSERT_NEAR(y[r * out + o], expected, 1e-6 * magnitude + 1e-7)
                    << "in " << in << " out " << out << " rows " << rows << " row " << r
                    << " output " << o << (kernel == DenseLayer::Kernel::kBest ? " best" : "")
                    << (backwards ? " backwards" : "");
              }
            }
          }
        }
      }
    }
  }
}

TEST(DenseLayerTest, ReluPassesNanAsTorchDoes) {
  const std::vector<float> w = {1.0f, -1.0f}, b = {0.0f, 0.0f};
  const DenseLayer layer(w.data(), b.data(), 1, 2);
  const float x[2] = {std::numeric_limits<float>::quiet_NaN(), 2.0f};
  for (auto kernel : {DenseLayer::Kernel::kBest, DenseLayer::Kernel::kPortable}) {
    float y[4];
    layer.apply(x, 2, y, true, kernel);
    EXPECT_TRUE(std::isnan(y[0]) && std::isnan(y[1]));
    EXPECT_EQ(y[2], 2.0f);
    EXPECT_EQ(y[3], 0.0f);
  }
}

TEST(DenseLayerTest, RejectsEmptySizes) {
  const float w = 1, b = 0;
  EXPECT_THROW(DenseLayer(&w, &b, 0, 1), std::invalid_argument);
  EXPECT_THROW(DenseLayer(&w, &b, 1, 0), std::invalid_argument);
}

}  // namespace
}  // namespace prospec::core
