#include "prospec/core/convolution_check.h"

#include <ATen/CPUGeneratorImpl.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace prospec::core {
namespace {

namespace F = torch::nn::functional;

std::string describe(EncoderCompute compute) {
  return std::string(compute.dtype == torch::kBFloat16 ? "bf16" : "fp32") +
         (compute.channels_last ? " channels-last" : " NCHW");
}

// The lowest cosine of `compute`'s stack against the fp64 reference, once per process and key.
double agreement(const NetworkConfig& network, const ObservationShape& shape,
                 EncoderCompute compute) {
  using Key = std::tuple<int, int, int64_t, int64_t, int64_t, int, bool>;
  static std::mutex mutex;
  static std::map<Key, double> measured;
  const Key key{
      network.num_filters, network.num_conv_layers,         shape.channels,       shape.height,
      shape.width,         static_cast<int>(compute.dtype), compute.channels_last};
  std::lock_guard<std::mutex> lock(mutex);
  const auto found = measured.find(key);
  if (found != measured.end()) return found->second;
  const double cosine = lowest_cosine(convolution_stack_results(network, shape, compute, false),
                                      convolution_stack_results(network, shape, compute, true));
  measured.emplace(key, cosine);
  return cosine;
}

}  // namespace

double lowest_cosine(const std::vector<torch::Tensor>& a, const std::vector<torch::Tensor>& b) {
  if (a.size() != b.size()) return 0.0;
  double lowest = 1.0;
  for (size_t i = 0; i < a.size(); ++i) {
    const auto x = a[i].detach().to(torch::kFloat64).flatten();
    const auto y = b[i].detach().to(torch::kFloat64).flatten();
    if (x.sizes() != y.sizes() || !torch::isfinite(x).all().item<bool>() ||
        !torch::isfinite(y).all().item<bool>()) {
      return 0.0;
    }
    const double nx = x.norm().item<double>(), ny = y.norm().item<double>();
    // Two zero tensors agree; a zero tensor against a non-zero one does not.
    const double cosine =
        nx > 0 && ny > 0 ? x.dot(y).item<double>() / (nx * ny) : (nx == 0 && ny == 0 ? 1.0 : 0.0);
    lowest = std::min(lowest, cosine);
  }
  return lowest;
}

std::vector<torch::Tensor> convolution_stack_results(const NetworkConfig& network,
                                                     const ObservationShape& shape,
                                                     EncoderCompute compute, bool reference) {
  // Its own generator: the check must not move the caller's random streams.
  auto gen = at::detail::createCPUGenerator(20261223);
  const auto frames = at::randint(0, 256, {2, shape.channels, shape.height, shape.width}, gen,
                                  torch::TensorOptions().dtype(torch::kUInt8));
  const auto master = reference ? torch::kFloat64 : torch::kFloat32;
  const auto dtype = reference ? torch::kFloat64 : compute.dtype;
  std::vector<torch::Tensor> weights, biases;
  int64_t in = shape.channels;
  for (int i = 0; i < network.num_conv_layers; ++i) {
    // He-scaled, so the activations neither vanish nor grow through the stack.
    const int64_t k = kEncoderConvKernel;
    const double scale = std::sqrt(2.0 / static_cast<double>(in * k * k));
    weights.push_back(
        (at::randn({network.num_filters, in, k, k}, gen) * scale).to(master).requires_grad_());
    biases.push_back((at::randn({network.num_filters}, gen) * 0.01).to(master).requires_grad_());
    in = network.num_filters;
  }
  auto x = frames.to(dtype) / 255.0;
  if (compute.channels_last && !reference) x = x.contiguous(at::MemoryFormat::ChannelsLast);
  for (int i = 0; i < network.num_conv_layers; ++i) {
    x = torch::relu(
        F::conv2d(x, weights[i].to(dtype),
                  F::Conv2dFuncOptions().bias(biases[i].to(dtype)).stride(encoder_conv_stride(i))));
  }
  const auto out = x.contiguous().to(master);
  out.pow(2).sum().backward();
  std::vector<torch::Tensor> results{out.detach()};
  for (const auto& w : weights) results.push_back(w.grad());
  return results;
}

EncoderCompute checked_encoder_compute(const NetworkConfig& network, const ObservationShape& shape,
                                       EncoderCompute wanted, std::string* note) {
  if (note) note->clear();
  if (!shape.pixels) return wanted;
  torch::AutoGradMode grad_on(true);  // callers may construct encoders under NoGradGuard
  const double asked = agreement(network, shape, wanted);
  if (asked >= kConvolutionAgreement) return wanted;
  EncoderCompute other = wanted;
  other.channels_last = !wanted.channels_last;
  const double instead = agreement(network, shape, other);
  std::ostringstream line;
  line << "libtorch's " << describe(wanted) << " convolutions with " << network.num_filters
       << " filters disagree with its reference kernels on this CPU (lowest cosine " << asked
       << " of outputs and weight gradients)";
  if (instead < kConvolutionAgreement) {
    line << ", and so do its " << describe(other) << " ones (" << instead
         << "): set network.num_filters to a multiple of 16 or use another libtorch";
    throw std::runtime_error(line.str());
  }
  line << ": the encoder computes " << describe(other) << " (agrees, " << instead << ")";
  static std::mutex said_mutex;
  static std::set<std::string> said;  // the learner's and the acting copy's encoders: one line
  {
    std::lock_guard<std::mutex> lock(said_mutex);
    if (said.insert(line.str()).second) std::fprintf(stderr, "prospec: %s\n", line.str().c_str());
  }
  if (note) *note = line.str();
  return other;
}

}  // namespace prospec::core
