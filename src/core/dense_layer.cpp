// DenseLayer: packing and the two kernels (AVX-512, chosen at run time, and the portable loop).
#include "prospec/core/dense_layer.h"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

#if defined(__x86_64__)
#include <immintrin.h>
#define PROSPEC_DENSE_AVX512 1
#endif

namespace prospec::core {
namespace {

// The arguments of one kernel call: a block of rows against one group of panels.
struct Block {
  const float* x;        // first row of the block, rows `x_stride` apart
  int64_t x_stride;      // = in
  int64_t in;            // inputs
  const float* weights;  // the group, [in][panels * 16]
  const float* bias;     // the group's bias, [panels * 16]
  float* y;              // first output of the block's first row
  int64_t y_stride;      // = out
  int64_t outputs;       // valid outputs in the group (the rest is padding)
  bool relu;
};

#ifdef PROSPEC_DENSE_AVX512
// Rows x panels accumulators of 16 outputs each stay in registers while the group's weights
// stream past once: each weight vector is loaded once and used by every row of the block.
// Software prefetch 4 KB ahead of the weight stream: the hardware prefetchers alone leave
// the 3-row kernel ~1.5x slower than a pure read of the same bytes (measured on the Xeon here).
constexpr int64_t kPrefetch = 1024;
template <int kRows, int kPanels>
__attribute__((target("avx512f"))) void block_avx512(const Block& b) {
  __m512 acc[kRows][kPanels];
  for (int r = 0; r < kRows; ++r) {
    for (int p = 0; p < kPanels; ++p) acc[r][p] = _mm512_setzero_ps();
  }
  const float* w = b.weights;
  for (int64_t i = 0; i < b.in; ++i, w += kPanels * 16) {
    __m512 wv[kPanels];
    for (int p = 0; p < kPanels; ++p) {
      _mm_prefetch(reinterpret_cast<const char*>(w + kPrefetch + 16 * p), _MM_HINT_T0);
      wv[p] = _mm512_loadu_ps(w + 16 * p);
      // Keeps the weights in registers: GCC otherwise folds the load into every row's FMA,
      // loading each weight vector kRows times (load ports, not FMAs, then set the pace).
      asm("" : "+v"(wv[p]));
    }
    for (int r = 0; r < kRows; ++r) {
      const __m512 xv = _mm512_set1_ps(b.x[r * b.x_stride + i]);
      for (int p = 0; p < kPanels; ++p) acc[r][p] = _mm512_fmadd_ps(xv, wv[p], acc[r][p]);
    }
  }
  for (int p = 0; p < kPanels; ++p) {
    const __m512 bias = _mm512_loadu_ps(b.bias + 16 * p);
    const int64_t valid = std::min<int64_t>(16, b.outputs - 16 * p);
    const __mmask16 mask = static_cast<__mmask16>((1u << valid) - 1u);
    for (int r = 0; r < kRows; ++r) {
      __m512 v = _mm512_add_ps(acc[r][p], bias);
      // max(0, v) with v second: a NaN passes through, as torch's ReLU lets it. The masked
      // form because GCC 12 warns about the plain one's undefined pass-through operand.
      if (b.relu) v = _mm512_mask_max_ps(v, 0xFFFF, _mm512_setzero_ps(), v);
      _mm512_mask_storeu_ps(b.y + r * b.y_stride + 16 * p, mask, v);
    }
  }
}

constexpr int kMaxBlockRows = 6;  // 6 x 4 accumulators + 4 weights + 1 input: 29 of 32 zmm

using BlockKernel = void (*)(const Block&);

template <int kRows, int... kPanels>
constexpr std::array<BlockKernel, sizeof...(kPanels)> row_kernels(
    std::integer_sequence<int, kPanels...>) {
  return {&block_avx512<kRows, kPanels + 1>...};
}

template <int... kRows>
constexpr auto kernel_table(std::integer_sequence<int, kRows...>) {
  return std::array<std::array<BlockKernel, 4>, sizeof...(kRows)>{
      row_kernels<kRows + 1>(std::make_integer_sequence<int, 4>{})...};
}

// kKernels[rows - 1][panels - 1]
constexpr auto kKernels = kernel_table(std::make_integer_sequence<int, kMaxBlockRows>{});
#endif

// The same arithmetic in plain loops (each output's sum in the same order as the AVX-512 one).
void block_portable(const Block& b, int64_t rows, int64_t panels) {
  const int64_t width = panels * 16;
  float acc[64];
  for (int64_t r = 0; r < rows; ++r) {
    std::fill(acc, acc + width, 0.0f);
    const float* x = b.x + r * b.x_stride;
    const float* w = b.weights;
    for (int64_t i = 0; i < b.in; ++i, w += width) {
      const float xi = x[i];
      for (int64_t l = 0; l < width; ++l) acc[l] += xi * w[l];
    }
    float* y = b.y + r * b.y_stride;
    for (int64_t l = 0; l < b.outputs; ++l) {
      const float v = acc[l] + b.bias[l];
      y[l] = b.relu ? std::max(v, 0.0f) : v;
    }
  }
}

}  // namespace

DenseLayer::DenseLayer(const float* weight, const float* bias, int64_t in, int64_t out)
    : in_(in), out_(out) {
  if (in < 1 || out < 1) {
    throw std::invalid_argument("DenseLayer: in and out must be >= 1, got " + std::to_string(in) +
                                " and " + std::to_string(out));
  }
  const int64_t panels = (out + kPanel - 1) / kPanel;
  packed_.assign(static_cast<size_t>(panels * kPanel * in), 0.0f);
  bias_.assign(static_cast<size_t>(panels * kPanel), 0.0f);
  std::copy(bias, bias + out, bias_.begin());
  float* dst = packed_.data();
  for (int64_t first = 0; first < panels; first += kGroupPanels) {
    group_offsets_.push_back(dst - packed_.data());
    const int64_t width = std::min(kGroupPanels, panels - first) * kPanel;
    const int64_t start = first * kPanel;
    // 16 outputs at a time: each input's 16 weights fill one destination cache line, read from
    // 16 source rows walked front to back (streams the prefetchers follow). Column by column
    // over all 64 rows, or row by row with scattered stores, made a sync 4x slower than a copy.
    const int64_t valid = std::min(width, out - start);
    for (int64_t l0 = 0; l0 < valid; l0 += kPanel) {
      const int64_t lanes = std::min(kPanel, valid - l0);
      const float* src = weight + (start + l0) * in;
      for (int64_t i = 0; i < in; ++i) {
        float* line = dst + i * width + l0;
        for (int64_t l = 0; l < lanes; ++l) line[l] = src[l * in + i];
      }
    }
    dst += in * width;
  }
}

bool DenseLayer::vectorised() {
#ifdef PROSPEC_DENSE_AVX512
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  return avx512;
#else
  return false;
#endif
}

void DenseLayer::apply(const float* x, int64_t rows, float* y, bool relu, Kernel kernel,
                       bool backwards) const {
  const int64_t panels = (out_ + kPanel - 1) / kPanel;
  const int64_t groups = static_cast<int64_t>(group_offsets_.size());
  const bool fast = kernel == Kernel::kBest && vectorised();
  for (int64_t n = 0; n < groups; ++n) {
    const int64_t g = backwards ? groups - 1 - n : n;
    const int64_t first = g * kGroupPanels;
    const int64_t group_panels = std::min(kGroupPanels, panels - first);
    const int64_t start = first * kPanel;
    Block block{x,
                in_,
                in_,
                packed_.data() + group_offsets_[g],
                bias_.data() + start,
                y + start,
                out_,
                std::min(out_ - start, group_panels * kPanel),
                relu};
#ifdef PROSPEC_DENSE_AVX512
    if (fast) {
      // Every row block reuses the group's weights, small enough to stay in L2 between blocks.
      for (int64_t row = 0; row < rows; row += kMaxBlockRows) {
        const int64_t block_rows = std::min<int64_t>(kMaxBlockRows, rows - row);
        block.x = x + row * in_;
        block.y = y + row * out_ + start;
        kKernels[block_rows - 1][group_panels - 1](block);
      }
    }
#endif
    if (!fast) block_portable(block, rows, group_panels);
  }
}

}  // namespace prospec::core
