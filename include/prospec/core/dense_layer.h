#pragma once
// One fully connected layer y = x W^T + b (optionally ReLU) for inference on a few rows, with its
// weights packed once for that: the acting copy's planner runs the 1024-wide actor on 1 to 9 rows
// and the critic on k (t+1) rows, where a BLAS call repacks the whole weight matrix every time
// and libtorch's per-op dispatch costs more than the arithmetic
// (docs/studies/acting_and_planner.md, "ProSpec components"). Free of torch: its users compile
// without the torch headers.

#include <cstdint>
#include <vector>

namespace prospec::core {

class DenseLayer {
 public:
  // Which kernel apply() runs: the best this CPU supports (AVX-512 where present) or the
  // portable loop every CPU runs (the fallback; selectable so tests check it on any machine).
  enum class Kernel { kBest, kPortable };

  DenseLayer() = default;
  // weight: row-major [out, in] (torch::nn::Linear's layout), bias: [out]. Throws
  // std::invalid_argument unless in, out >= 1.
  DenseLayer(const float* weight, const float* bias, int64_t in, int64_t out);

  // x: row-major [rows, in] -> y: row-major [rows, out]; relu applies max(0, .) after the bias.
  // x and y must not overlap. `backwards` walks the output groups last to first (the same
  // values): a caller that streams a layer larger than L2 many times in a row alternates the
  // direction, so each pass starts on what the previous one left in L2.
  void apply(const float* x, int64_t rows, float* y, bool relu, Kernel kernel = Kernel::kBest,
             bool backwards = false) const;

  int64_t in() const { return in_; }
  int64_t out() const { return out_; }
  // Whether Kernel::kBest is the AVX-512 kernel on this CPU.
  static bool vectorised();

 private:
  static constexpr int64_t kPanel = 16;  // outputs per AVX-512 register
  static constexpr int64_t kGroupPanels = 4;

  int64_t in_ = 0, out_ = 0;
  // Groups of up to kGroupPanels panels of kPanel outputs (the last panel zero-padded); a group
  // of p panels is stored [in][p * kPanel], so its kernel streams it front to back once per
  // block of rows.
  std::vector<float> packed_;
  std::vector<float> bias_;             // [out rounded up to kPanel], zero-padded
  std::vector<int64_t> group_offsets_;  // where each group starts in packed_
};

}  // namespace prospec::core
