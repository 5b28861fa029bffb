// libtorch's fast CPU convolutions (oneDNN) checked against its reference kernels, for the
// encoder's own shapes, before an encoder trusts them. Not every build computes them right:
// Debian 13's libtorch 2.6 (oneDNN 3.7.2) on an AVX-512 CPU gets NCHW convolutions with 4, 8,
// 12 or 24 channels wrong (fp32: the weight gradients; bf16: the outputs too; NaN in some
// runs), while channels-last and multiples of 16 are right (docs/decisions.md, "Convolutions
// checked at start").
#pragma once

#include <string>
#include <vector>

#include <torch/torch.h>

#include "prospec/core/config.h"
#include "prospec/core/networks.h"

namespace prospec::core {

// Below this, two computations of the same tensor disagree: the right bf16 paths measure
// >= 0.99998 against fp64, the wrong ones above <= 0.97.
constexpr double kConvolutionAgreement = 0.999;

// The lowest cosine similarity between matching tensors of `a` and `b` (0 where one has a NaN
// or an Inf, or where the sizes differ).
double lowest_cosine(const std::vector<torch::Tensor>& a, const std::vector<torch::Tensor>& b);

// The encoder's convolution stack (its filters, layers, first stride and input shape) on a
// fixed batch of two random frames, computed as `compute` says: the stack's output, then the
// gradient of sum(output^2) for each convolution's weight. fp64 (`reference` true) runs on
// libtorch's own kernels, which oneDNN does not serve.
std::vector<torch::Tensor> convolution_stack_results(const NetworkConfig& network,
                                                     const ObservationShape& shape,
                                                     EncoderCompute compute, bool reference);

// `wanted` where its convolutions agree with the reference, else the other layout where that
// one does (with the one line that says so in *note, and on stderr once per process and
// shape); throws std::runtime_error (one line) where neither does. CPU pixel encoders only:
// state encoders and CUDA return `wanted` unchecked. Checked once per shape and compute.
EncoderCompute checked_encoder_compute(const NetworkConfig& network, const ObservationShape& shape,
                                       EncoderCompute wanted, std::string* note = nullptr);

}  // namespace prospec::core
