// Image augmentation of sampled pixel batches, on the batch's device: random crop (or pad +
// random shift) and per-sample intensity scaling (Table 14 "random crop & intensity"). All random
// numbers come from a CPU generator, so a seed means the same augmentation on every device.
#pragma once

#include <torch/torch.h>

#include <cstdint>

#include "prospec/core/config.h"

namespace prospec::core {

class Augmenter {
 public:
  // render_size: side of stored frames; image_size: side the encoder takes.
  Augmenter(const AugmentationConfig& config, int64_t render_size, int64_t image_size);
  // No augmentation at all (mode none, no intensity): for centre() only, the acting view.
  static Augmenter centre_only(int64_t render_size, int64_t image_size);

  // frames: [N, C, R, R] or [N, U, C, R, R] uint8 (or float 0..255), any device. Returns float
  // [.., image, image]: crop offsets are uniform in 0..(R - image) inclusive per image; the
  // intensity factor 1 + scale * clamp(N(0,1), -2, 2) is drawn per image.
  torch::Tensor augment(const torch::Tensor& frames, at::Generator& gen) const;
  // The evaluation/acting view: centre crop, float, no randomness.
  torch::Tensor centre(const torch::Tensor& frames) const;

  int64_t image_size() const { return image_size_; }

 private:
  torch::Tensor crop(const torch::Tensor& images, const torch::Tensor& top,
                     const torch::Tensor& left) const;
  // Mode shift on CPU uint8 frames: the replicate-padded window at (top, left), as float.
  torch::Tensor shift_from_bytes(const torch::Tensor& images, const torch::Tensor& top,
                                 const torch::Tensor& left) const;
  AugmentationConfig config_;
  int64_t render_size_, image_size_;
};

}  // namespace prospec::core
