#include "prospec/core/networks.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "prospec/core/update_abandon.h"

namespace prospec::core {
namespace {

namespace F = torch::nn::functional;

torch::nn::Sequential mlp(int64_t in, int64_t hidden, int64_t out) {
  return torch::nn::Sequential(torch::nn::Linear(in, hidden), torch::nn::ReLU(),
                               torch::nn::Linear(hidden, hidden), torch::nn::ReLU(),
                               torch::nn::Linear(hidden, out));
}

void check_rank(const torch::Tensor& t, int64_t rank, const char* what) {
  if (t.dim() != rank) {
    std::ostringstream msg;
    msg << what << ": expected a rank-" << rank << " tensor, got " << t.sizes();
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace

EncoderImpl::EncoderImpl(const NetworkConfig& config, const ObservationShape& shape,
                         EncoderCompute compute)
    : shape_(shape), compute_(compute), latent_dim_(config.latent_dim) {
  if (compute_.dtype != torch::kFloat32 && compute_.dtype != torch::kBFloat16) {
    throw std::invalid_argument("Encoder: compute dtype must be float32 or bfloat16");
  }
  body_ = register_module("body", torch::nn::Sequential());
  int64_t flat = 0;
  if (shape.pixels) {
    int64_t in = shape.channels;
    for (int i = 0; i < config.num_conv_layers; ++i) {
      convs_.emplace_back(torch::nn::Conv2dOptions(in, config.num_filters, kEncoderConvKernel)
                              .stride(encoder_conv_stride(i)));
      body_->push_back(convs_.back());
      body_->push_back(torch::nn::ReLU());
      in = config.num_filters;
    }
    torch::NoGradGuard no_grad;
    flat = body_->forward(torch::zeros({1, shape.channels, shape.height, shape.width}))
               .flatten(1)
               .size(1);
  } else {
    int64_t in = shape.state_dim;
    for (int i = 0; i < config.state_hidden_layers; ++i) {
      body_->push_back(torch::nn::Linear(in, config.state_hidden_dim));
      body_->push_back(torch::nn::ReLU());
      in = config.state_hidden_dim;
    }
    flat = in;
  }
  fc_ = register_module("fc", torch::nn::Linear(flat, latent_dim_));
  norm_ = register_module("norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({latent_dim_})));
  init_weights(*this);
}

torch::Tensor EncoderImpl::features(const torch::Tensor& obs) {
  if (shape_.pixels) {
    check_rank(obs, 4, "Encoder pixels");
    if (obs.size(1) != shape_.channels || obs.size(2) != shape_.height ||
        obs.size(3) != shape_.width) {
      std::ostringstream msg;
      msg << "Encoder: expected [B, " << shape_.channels << ", " << shape_.height << ", "
          << shape_.width << "], got " << obs.sizes();
      throw std::invalid_argument(msg.str());
    }
    return pixel_features(obs);
  }
  check_rank(obs, 2, "Encoder state");
  if (obs.size(1) != shape_.state_dim) {
    std::ostringstream msg;
    msg << "Encoder: expected [B, " << shape_.state_dim << "], got " << obs.sizes();
    throw std::invalid_argument(msg.str());
  }
  return fc_(body_->forward(obs.to(torch::kFloat32)));
}

torch::Tensor EncoderImpl::pixel_features(const torch::Tensor& obs) {
  if (compute_.dtype == torch::kFloat32 && !compute_.channels_last) {
    return fc_(body_->forward(obs.to(torch::kFloat32) / 255.0).flatten(1));
  }
  // The same layers as body_ and fc_, on weights cast to the compute dtype. 0..255 are exact in
  // bf16 (8 significant bits), so only x / 255 and the products round.
  const auto dtype = compute_.dtype;
  auto x = obs.to(dtype) / 255.0;
  if (compute_.channels_last) x = x.contiguous(at::MemoryFormat::ChannelsLast);
  for (auto& conv : convs_) {
    const auto& o = conv->options;
    x = torch::relu(
        F::conv2d(x, conv->weight.to(dtype),
                  F::Conv2dFuncOptions().bias(conv->bias.to(dtype)).stride(o.stride())));
  }
  // flatten(1) of an NHWC tensor is a copy in NCHW order: the fc's weights mean the same.
  x = x.contiguous().flatten(1);
  return F::linear(x, fc_->weight.to(dtype), fc_->bias.to(dtype)).to(torch::kFloat32);
}

torch::Tensor EncoderImpl::forward(const torch::Tensor& obs) {
  return torch::tanh(norm_(features(obs)));
}

ActorImpl::ActorImpl(int64_t latent_dim, int64_t action_dim, const NetworkConfig& config)
    : action_dim_(action_dim), log_std_min_(config.log_std_min), log_std_max_(config.log_std_max) {
  trunk_ = register_module("trunk", mlp(latent_dim, config.hidden_dim, 2 * action_dim));
  init_weights(*this);
}

std::pair<torch::Tensor, torch::Tensor> ActorImpl::forward(const torch::Tensor& z) {
  check_rank(z, 2, "Actor");
  auto out = trunk_->forward(z).chunk(2, /*dim=*/1);
  auto log_std = log_std_min_ + 0.5 * (log_std_max_ - log_std_min_) * (torch::tanh(out[1]) + 1);
  return {out[0], log_std};
}

PolicySample ActorImpl::sample(const torch::Tensor& z, OptionalGenerator gen, double noise_scale) {
  auto [mu, log_std] = forward(z);
  if (noise_scale != 1.0) log_std = log_std + std::log(noise_scale);
  auto noise =
      torch::randn(mu.sizes(), gen, torch::TensorOptions().dtype(mu.dtype())).to(mu.device());
  auto u = mu + noise * log_std.exp();
  // log N(u; mu, std) - sum log(1 - tanh(u)^2), the latter as 2 (log 2 - u - softplus(-2u))
  // which stays finite where tanh saturates.
  auto gaussian = (-0.5 * noise.pow(2) - log_std - 0.5 * std::log(2 * M_PI)).sum(1, true);
  auto squash = (2.0 * (std::log(2.0) - u - torch::softplus(-2.0 * u))).sum(1, true);
  return {torch::tanh(u), gaussian - squash, torch::tanh(mu)};
}

torch::Tensor ActorImpl::mean_action(const torch::Tensor& z) {
  return torch::tanh(forward(z).first);
}

CriticImpl::CriticImpl(int64_t latent_dim, int64_t action_dim, const NetworkConfig& config) {
  q1_ = register_module("q1", mlp(latent_dim + action_dim, config.hidden_dim, 1));
  q2_ = register_module("q2", mlp(latent_dim + action_dim, config.hidden_dim, 1));
  init_weights(*this);
}

std::pair<torch::Tensor, torch::Tensor> CriticImpl::forward(const torch::Tensor& z,
                                                            const torch::Tensor& a) {
  check_rank(z, 2, "Critic latent");
  check_rank(a, 2, "Critic action");
  auto za = torch::cat({z, a}, 1);
  return {q1_->forward(za), q2_->forward(za)};
}

torch::Tensor CriticImpl::min_q(const torch::Tensor& z, const torch::Tensor& a) {
  auto [q1, q2] = forward(z, a);
  return torch::min(q1, q2);
}

void init_weights(torch::nn::Module& module) {
  torch::NoGradGuard no_grad;
  for (auto& child : module.modules(/*include_self=*/false)) {
    if (auto* linear = child->as<torch::nn::Linear>()) {
      torch::nn::init::orthogonal_(linear->weight);
      if (linear->bias.defined()) linear->bias.zero_();
    } else if (auto* conv = child->as<torch::nn::Conv2d>()) {
      // Delta-orthogonal: an orthogonal matrix at the kernel centre, zeros elsewhere.
      auto& w = conv->weight;
      w.zero_();
      auto centre = torch::empty({w.size(0), w.size(1)});
      torch::nn::init::orthogonal_(centre, std::sqrt(2.0));  // ReLU gain
      w.select(3, w.size(3) / 2).select(2, w.size(2) / 2).copy_(centre);
      if (conv->bias.defined()) conv->bias.zero_();
    }
  }
}

namespace {

// Parameters then buffers, by name, with their shapes checked against each other.
std::vector<std::pair<torch::Tensor, torch::Tensor>> matched_tensors(const torch::nn::Module& from,
                                                                     torch::nn::Module& to) {
  std::vector<std::pair<torch::Tensor, torch::Tensor>> pairs;
  auto match = [&pairs](const torch::OrderedDict<std::string, torch::Tensor>& src,
                        const torch::OrderedDict<std::string, torch::Tensor>& dst,
                        const char* kind) {
    if (src.size() != dst.size()) {
      std::ostringstream msg;
      msg << "copy_parameters: " << kind << " count differs (" << src.size() << " vs " << dst.size()
          << ")";
      throw std::invalid_argument(msg.str());
    }
    for (const auto& item : src) {
      const torch::Tensor* target = dst.find(item.key());
      if (target == nullptr) {
        throw std::invalid_argument(std::string("copy_parameters: no ") + kind + " named '" +
                                    item.key() + "' in the destination");
      }
      if (target->sizes() != item.value().sizes()) {
        std::ostringstream msg;
        msg << "copy_parameters: " << kind << " '" << item.key() << "' has shape "
            << item.value().sizes() << " in the source but " << target->sizes()
            << " in the destination";
        throw std::invalid_argument(msg.str());
      }
      pairs.emplace_back(item.value(), *target);
    }
  };
  match(from.named_parameters(true), to.named_parameters(true), "parameter");
  match(from.named_buffers(true), to.named_buffers(true), "buffer");
  return pairs;
}

}  // namespace

void copy_parameters(const torch::nn::Module& from, torch::nn::Module& to) {
  auto pairs = matched_tensors(from, to);  // throws before anything is written
  torch::NoGradGuard no_grad;
  for (auto& [src, dst] : pairs) dst.copy_(src);
}

void soft_update(const torch::nn::Module& online, torch::nn::Module& target, double tau) {
  if (!(tau >= 0 && tau <= 1)) throw std::invalid_argument("soft_update: tau must be in [0, 1]");
  auto pairs = matched_tensors(online, target);
  torch::NoGradGuard no_grad;
  for (auto& [src, dst] : pairs) {
    if (dst.is_floating_point()) {
      dst.mul_(1.0 - tau).add_(src, tau);
    } else {
      dst.copy_(src);
    }
  }
}

torch::Tensor encode_in_chunks(EncoderImpl& encoder, const torch::Tensor& obs, int64_t chunk) {
  throw_if_abandoned();  // a stop need not wait for the rest of a long update
  if (chunk <= 0 || obs.size(0) <= chunk || obs.is_cuda()) return encoder.forward(obs);
  std::vector<torch::Tensor> parts;
  for (const auto& part : obs.split(chunk, 0)) {
    if (!parts.empty()) throw_if_abandoned();
    parts.push_back(encoder.forward(part));
  }
  return torch::cat(parts, 0);
}

}  // namespace prospec::core
