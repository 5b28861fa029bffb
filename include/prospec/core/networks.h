// The SAC networks of the CURL pixel pipeline (the paper's C.1 and SPR-dagger base): a shared
// encoder, a tanh-Gaussian actor and a twin-Q critic, plus parameter copy / EMA helpers.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <utility>
#include <vector>

#include "prospec/core/config.h"
#include "prospec/core/optional_generator.h"

namespace prospec::core {

// What the encoder sees: a stack of rgb frames after cropping, or a proprioceptive vector.
struct ObservationShape {
  bool pixels = true;
  int64_t channels = 9;  // 3 * frame_stack
  int64_t height = 84, width = 84;
  int64_t state_dim = 0;  // only for !pixels
};

struct PolicySample {
  torch::Tensor action;    // [B, A], tanh-squashed into (-1, 1)
  torch::Tensor log_prob;  // [B, 1], including the tanh change-of-variables correction
  torch::Tensor mean;      // [B, A], tanh(mean of the Gaussian)
};

// How the pixel encoder computes; its weights, their gradients and the optimiser state stay fp32
// either way (encoder_compute() in sac_learner.h reads it from SystemConfig).
struct EncoderCompute {
  // kFloat32, or kBFloat16: the convolutions and the fc run on bf16 copies of the weights and
  // the input (the casts are in the autograd graph, so the gradients reach the fp32 weights);
  // LayerNorm, tanh and everything after the encoder stay fp32.
  torch::Dtype dtype = torch::kFloat32;
  bool channels_last = false;  // NHWC activations for the convolutions (oneDNN's own layout)
};

// The pixel encoder's convolutions (DrQ/CURL): square kernels of this size, stride 2 for the first
// layer and 1 after it (84 -> 41 -> 39 -> 37 -> 35). The encoder and convolution_check.cpp's
// stand-in stack both read them here.
constexpr int64_t kEncoderConvKernel = 3;
constexpr int64_t encoder_conv_stride(int layer) { return layer == 0 ? 2 : 1; }

// Pixels: x/255 -> conv 3x3 s2 -> (num_conv_layers-1) x conv 3x3 s1, ReLU each -> fc -> LayerNorm
// -> tanh. State: MLP -> fc -> LayerNorm -> tanh, so the latent means the same kind of thing.
class EncoderImpl : public torch::nn::Module {
 public:
  EncoderImpl(const NetworkConfig& config, const ObservationShape& shape,
              EncoderCompute compute = {});
  // pixels: [B, C, H, W] uint8 or float in 0..255; state: [B, S] float. Returns [B, latent_dim].
  torch::Tensor forward(const torch::Tensor& obs);
  int64_t latent_dim() const { return latent_dim_; }
  const ObservationShape& shape() const { return shape_; }
  const EncoderCompute& compute() const { return compute_; }

 private:
  torch::Tensor features(const torch::Tensor& obs);        // checked input -> fc output (fp32)
  torch::Tensor pixel_features(const torch::Tensor& obs);  // convs and fc, in compute_.dtype
  ObservationShape shape_;
  EncoderCompute compute_;
  int64_t latent_dim_;
  torch::nn::Sequential body_{nullptr};   // convs (pixels) or hidden MLP layers (state)
  std::vector<torch::nn::Conv2d> convs_;  // body_'s convolutions, in order (pixels)
  torch::nn::Linear fc_{nullptr};
  torch::nn::LayerNorm norm_{nullptr};
};
TORCH_MODULE(Encoder);

// latent -> hidden -> hidden -> (mean, log_std); log_std = min + (max-min) * (tanh + 1) / 2.
class ActorImpl : public torch::nn::Module {
 public:
  ActorImpl(int64_t latent_dim, int64_t action_dim, const NetworkConfig& config);
  // Pre-squash mean [B, A] and log_std [B, A] in [log_std_min, log_std_max].
  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& z);
  // Reparameterised sample; the Gaussian noise is drawn on the CPU from `gen` (a CPU generator)
  // and moved to z's device, so the same seed gives the same actions on every device.
  // noise_scale T scales the Gaussian's std (the planner's candidate temperature; 1 = the
  // policy); log_prob is that of the scaled Gaussian.
  PolicySample sample(const torch::Tensor& z, OptionalGenerator gen = kNoGenerator,
                      double noise_scale = 1.0);
  torch::Tensor mean_action(const torch::Tensor& z);  // tanh(mean), the deterministic policy
  int64_t action_dim() const { return action_dim_; }
  double log_std_min() const { return log_std_min_; }
  double log_std_max() const { return log_std_max_; }

 private:
  int64_t action_dim_;
  double log_std_min_, log_std_max_;
  torch::nn::Sequential trunk_{nullptr};
};
TORCH_MODULE(Actor);

// Twin Q: each (latent ++ action) -> hidden -> hidden -> 1.
class CriticImpl : public torch::nn::Module {
 public:
  CriticImpl(int64_t latent_dim, int64_t action_dim, const NetworkConfig& config);
  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& z, const torch::Tensor& a);
  torch::Tensor min_q(const torch::Tensor& z, const torch::Tensor& a);

 private:
  torch::nn::Sequential q1_{nullptr}, q2_{nullptr};
};
TORCH_MODULE(Critic);

// Orthogonal init for linear layers (bias 0), delta-orthogonal for convs (orthogonal centre tap,
// zero elsewhere, ReLU gain): the CURL/SAC-AE initialisation. Applied by the constructors.
void init_weights(torch::nn::Module& module);

// Copies parameters and buffers (no grad, same names and shapes). Throws std::invalid_argument
// naming the first mismatch; `to` is untouched on a mismatch.
void copy_parameters(const torch::nn::Module& from, torch::nn::Module& to);

// target <- tau * online + (1 - tau) * target, parameters and buffers, in place, no grad.
void soft_update(const torch::nn::Module& online, torch::nn::Module& target, double tau);

// The encoder on `obs` in passes of `chunk` rows (chunk <= 0: one pass), concatenated. Same
// result as one pass (the encoder is per-sample); faster on CPU, where conv is super-linear in
// batch size (docs/studies/learning_core.md, "Learning core"). With grad, each chunk is its own
// conv node, so the backward runs per chunk too. A CPU workaround only: on CUDA, where one large
// pass is what the GPU is fast at, it is always one pass. Checks throw_if_abandoned()
// (update_abandon.h) before each chunk.
torch::Tensor encode_in_chunks(EncoderImpl& encoder, const torch::Tensor& obs, int64_t chunk);

}  // namespace prospec::core
