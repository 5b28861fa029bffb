// The convolution check: how it compares, that its reference is libtorch's own kernels, and
// what it chooses.
#include <gtest/gtest.h>

#include "prospec/core/convolution_check.h"

namespace prospec::core {
namespace {

NetworkConfig filters(int n) {
  NetworkConfig network;
  network.num_filters = n;
  return network;
}

ObservationShape pixels() { return {true, 9, 84, 84, 0}; }

TEST(ConvolutionCheck, LowestCosineFindsTheOneTensorThatDisagrees) {
  const auto x = torch::randn({4, 5});
  const auto y = torch::randn({7});
  EXPECT_NEAR(lowest_cosine({x, y}, {x.clone(), y * 3.0}), 1.0, 1e-12);  // scale-free
  auto half_wrong = y.clone();
  half_wrong.narrow(0, 0, 4).neg_();
  EXPECT_LT(lowest_cosine({x, y}, {x, half_wrong}), kConvolutionAgreement);
  auto nan = x.clone();
  nan[1][2] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(lowest_cosine({x}, {nan}), 0.0);
  EXPECT_EQ(lowest_cosine({torch::zeros({3})}, {torch::zeros({3})}), 1.0);
  EXPECT_EQ(lowest_cosine({torch::zeros({3})}, {torch::ones({3})}), 0.0);
  EXPECT_EQ(lowest_cosine({x}, {x.flatten().narrow(0, 0, 10)}), 0.0);
  EXPECT_EQ(lowest_cosine({x}, {x, y}), 0.0);
}

// The fp64 reference is what libtorch's own fp32 kernels (oneDNN switched off) compute.
TEST(ConvolutionCheck, TheReferenceIsLibtorchsOwnKernels) {
  const auto reference = convolution_stack_results(filters(8), pixels(), {}, true);
  ASSERT_EQ(reference.size(), 5u);  // the output and four weight gradients
  EXPECT_EQ(reference[0].sizes(), (std::vector<int64_t>{2, 8, 35, 35}));
  EXPECT_EQ(reference[1].sizes(), (std::vector<int64_t>{8, 9, 3, 3}));
  const bool was = at::globalContext().userEnabledMkldnn();
  at::globalContext().setUserEnabledMkldnn(false);
  const auto own = convolution_stack_results(filters(8), pixels(), {}, false);
  at::globalContext().setUserEnabledMkldnn(was);
  EXPECT_GT(lowest_cosine(own, reference), 1 - 1e-9);
  for (size_t i = 0; i < own.size(); ++i) {
    EXPECT_LT((own[i].to(torch::kFloat64) - reference[i]).abs().max().item<double>(),
              1e-4 * reference[i].abs().max().item<double>())
        << i;
  }
}

// A compute whose kernels agree is kept, note empty; one that does not gives way to the other
// layout, said in one line. Which of the two happens is this libtorch's (Debian 12: kept
// everywhere; Debian 13 on AVX-512: NCHW with 8 filters gives way).
TEST(ConvolutionCheck, KeepsTheAskedLayoutWhereItAgreesAndSaysWhenItDoesNot) {
  for (const int n : {8, 32}) {
    for (const auto dtype : {torch::kFloat32, torch::kBFloat16}) {
      for (const bool channels_last : {false, true}) {
        const EncoderCompute wanted{dtype, channels_last};
        const double asked =
            lowest_cosine(convolution_stack_results(filters(n), pixels(), wanted, false),
                          convolution_stack_results(filters(n), pixels(), wanted, true));
        std::string note = "stale";
        const auto chosen = checked_encoder_compute(filters(n), pixels(), wanted, &note);
        EXPECT_EQ(chosen.dtype, dtype);
        if (asked >= kConvolutionAgreement) {
          EXPECT_EQ(chosen.channels_last, channels_last) << n << " " << dtype;
          EXPECT_TRUE(note.empty()) << note;
        } else {
          EXPECT_NE(chosen.channels_last, channels_last) << n << " " << dtype;
          EXPECT_NE(note.find("disagree with its reference kernels"), std::string::npos) << note;
          EXPECT_EQ(note.find('\n'), std::string::npos);
          const double instead =
              lowest_cosine(convolution_stack_results(filters(n), pixels(), chosen, false),
                            convolution_stack_results(filters(n), pixels(), chosen, true));
          EXPECT_GE(instead, kConvolutionAgreement);
        }
      }
    }
  }
}

TEST(ConvolutionCheck, StateEncodersAreNotChecked) {
  const ObservationShape state{false, 0, 0, 0, 5};
  std::string note = "stale";
  const EncoderCompute wanted{torch::kBFloat16, true};
  const auto chosen = checked_encoder_compute(filters(8), state, wanted, &note);
  EXPECT_EQ(chosen.dtype, wanted.dtype);
  EXPECT_EQ(chosen.channels_last, wanted.channels_last);
  EXPECT_TRUE(note.empty());
}

}  // namespace
}  // namespace prospec::core
