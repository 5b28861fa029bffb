#include "prospec/core/augmentation.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace prospec::core {

Augmenter::Augmenter(const AugmentationConfig& config, int64_t render_size, int64_t image_size)
    : config_(config), render_size_(render_size), image_size_(image_size) {
  if (image_size < 1 || render_size < image_size) {
    throw std::invalid_argument("Augmenter: need 1 <= image_size <= render_size");
  }
  if (config.mode == "shift" && render_size != image_size) {
    throw std::invalid_argument("Augmenter: mode 'shift' needs render_size == image_size");
  }
  if (config.mode != "crop" && config.mode != "shift" && config.mode != "none") {
    throw std::invalid_argument("Augmenter: unknown mode '" + config.mode + "'");
  }
}

Augmenter Augmenter::centre_only(int64_t render_size, int64_t image_size) {
  AugmentationConfig none;
  none.mode = "none";
  none.intensity = false;
  return Augmenter(none, render_size, image_size);
}

// out[n] = images[n, :, top[n] : top[n] + image, left[n] : left[n] + image], one strided copy per
// image: no int64 index tensors as large as the batch (a gather needs one per output element).
torch::Tensor Augmenter::crop(const torch::Tensor& images, const torch::Tensor& top,
                              const torch::Tensor& left) const {
  const int64_t n = images.size(0);
  auto out = torch::empty({n, images.size(1), image_size_, image_size_}, images.options());
  auto t = top.to(torch::kCPU).contiguous(), l = left.to(torch::kCPU).contiguous();
  const int64_t* tp = t.data_ptr<int64_t>();
  const int64_t* lp = l.data_ptr<int64_t>();
  for (int64_t i = 0; i < n; ++i) {
    out[i].copy_(images[i].narrow(1, tp[i], image_size_).narrow(2, lp[i], image_size_));
  }
  return out;
}

// The padded frame's window read straight from the stored bytes, clamped to the edge as
// replicate padding is: no padded float copy of the batch (libtorch 1.13's float replication pad
// and the conversion before it took ~1/6 of a pixel ProSpec-NP run's time here, perf on the
// trainer). Values are those of pad-then-crop exactly (uint8 -> float is exact).
torch::Tensor Augmenter::shift_from_bytes(const torch::Tensor& images, const torch::Tensor& top,
                                          const torch::Tensor& left) const {
  auto source = images.contiguous();
  const int64_t n = source.size(0), channels = source.size(1);
  const int64_t h = source.size(2), w = source.size(3), side = image_size_, pad = config_.pad;
  auto out = torch::empty({n, channels, side, side}, torch::kFloat32);
  const uint8_t* in = source.data_ptr<uint8_t>();
  float* o = out.data_ptr<float>();
  const int64_t* tp = top.data_ptr<int64_t>();
  const int64_t* lp = left.data_ptr<int64_t>();
  for (int64_t i = 0; i < n; ++i) {
    const int64_t dy = tp[i] - pad, dx = lp[i] - pad;  // window origin in frame coordinates
    // Output columns [first, last) read column x + dx; those before read column 0, after w - 1.
    const int64_t first = std::clamp<int64_t>(-dx, 0, side);
    const int64_t last = std::clamp<int64_t>(w - dx, first, side);
    for (int64_t c = 0; c < channels; ++c) {
      const uint8_t* plane = in + (i * channels + c) * h * w;
      for (int64_t y = 0; y < side; ++y) {
        const uint8_t* row = plane + std::clamp<int64_t>(y + dy, 0, h - 1) * w;
        float* dst = o + ((i * channels + c) * side + y) * side;
        for (int64_t x = 0; x < first; ++x) dst[x] = row[0];
        for (int64_t x = first; x < last; ++x) dst[x] = row[x + dx];
        for (int64_t x = last; x < side; ++x) dst[x] = row[w - 1];
      }
    }
  }
  return out;
}

torch::Tensor Augmenter::augment(const torch::Tensor& frames, at::Generator& gen) const {
  if (frames.dim() != 4 && frames.dim() != 5) {
    std::ostringstream msg;
    msg << "Augmenter: expected [N,C,H,W] or [N,U,C,H,W], got " << frames.sizes();
    throw std::invalid_argument(msg.str());
  }
  if (frames.size(-1) != render_size_ || frames.size(-2) != render_size_) {
    throw std::invalid_argument("Augmenter: frames are not render_size x render_size");
  }
  auto shape = frames.sizes().vec();
  auto images = frames.reshape({-1, shape[shape.size() - 3], render_size_, render_size_});
  const int64_t n = images.size(0);
  torch::Tensor out;
  if (config_.mode == "none") {
    out = centre(images);
  } else {
    const bool shift = config_.mode == "shift";
    const int64_t padded = render_size_ + (shift ? 2 * config_.pad : 0);
    const int64_t max_offset = padded - image_size_;  // inclusive upper bound
    auto top = torch::randint(0, max_offset + 1, {n}, gen, torch::kInt64);
    auto left = torch::randint(0, max_offset + 1, {n}, gen, torch::kInt64);
    if (shift && images.device().is_cpu() && images.scalar_type() == torch::kUInt8) {
      out = shift_from_bytes(images, top, left);
    } else if (shift) {
      namespace F = torch::nn::functional;
      const int64_t p = config_.pad;
      out = crop(F::pad(images.to(torch::kFloat32),
                        F::PadFuncOptions({p, p, p, p}).mode(torch::kReplicate)),
                 top, left);
    } else {  // crop uint8 frames before converting: 4x less memory traffic
      out = crop(images, top, left).to(torch::kFloat32);
    }
  }
  if (config_.intensity) {
    auto noise = torch::randn({n}, gen, torch::kFloat32).clamp(-2.0, 2.0);
    const auto factor = (1.0 + config_.intensity_scale * noise.to(out.device())).view({n, 1, 1, 1});
    // In place where `out` is our own copy: a second tensor of the whole batch (650 MB for the
    // ProSpec sequences at batch 512) doubles the memory traffic and, past glibc's trim
    // threshold, every update's page faults (3.1 s against 0.04 s measured,
    // docs/studies/pixel_updates.md).
    const bool own = !out.storage().is_alias_of(frames.storage());
    out = own ? out.mul_(factor) : out * factor;
  }
  shape[shape.size() - 1] = image_size_;
  shape[shape.size() - 2] = image_size_;
  return out.view(shape);
}

torch::Tensor Augmenter::centre(const torch::Tensor& frames) const {
  const int64_t offset = (render_size_ - image_size_) / 2;
  return frames.narrow(-2, offset, image_size_).narrow(-1, offset, image_size_).to(torch::kFloat32);
}

}  // namespace prospec::core
