// FastFlowStep: FlowDynamics::forward on DenseLayers.
#include "prospec/core/fast_flow_step.h"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace prospec::core {

FastFlowStep::FastFlowStep(DenseLayer projection, Coupling action_coupling,
                           Coupling latent_coupling, double scale_bound)
    : projection_(std::move(projection)),
      action_coupling_(std::move(action_coupling)),
      latent_coupling_(std::move(latent_coupling)),
      scale_bound_(static_cast<float>(scale_bound)) {
  const int64_t d = latent_dim() - projection_.out(), projected = projection_.out();
  if (d < 1 || action_coupling_[0].in() != projected ||
      action_coupling_[0].out() != action_coupling_[1].in() || action_coupling_[1].out() != 2 * d ||
      latent_coupling_[0].in() != d || latent_coupling_[0].out() != latent_coupling_[1].in() ||
      latent_coupling_[1].out() != 2 * projected) {
    throw std::invalid_argument("FastFlowStep: layer sizes do not make a flow step");
  }
}

void FastFlowStep::coupling(const Coupling& net, const float* input, int64_t rows) {
  hidden_.resize(static_cast<size_t>(rows * net[0].out()));
  out_.resize(static_cast<size_t>(rows * net[1].out()));
  net[0].apply(input, rows, hidden_.data(), true);
  net[1].apply(hidden_.data(), rows, out_.data(), false);
}

void FastFlowStep::forward(const float* z, const float* a, int64_t rows, float* z_next) {
  const int64_t dim = latent_dim(), d = action_dim(), projected = dim - d;
  const float b = scale_bound_;
  z_proj_.resize(static_cast<size_t>(rows * projected));
  y1_.resize(static_cast<size_t>(rows * d));
  projection_.apply(z, rows, z_proj_.data(), false);

  coupling(action_coupling_, z_proj_.data(), rows);
  for (int64_t r = 0; r < rows; ++r) {
    const float* sc_raw = out_.data() + r * 2 * d;
    for (int64_t i = 0; i < d; ++i) {
      const float log_scale = b * std::tanh(sc_raw[i] / b);
      y1_[r * d + i] = a[r * d + i] * std::exp(log_scale) + sc_raw[d + i];
    }
  }
  coupling(latent_coupling_, y1_.data(), rows);
  for (int64_t r = 0; r < rows; ++r) {
    const float* sc_raw = out_.data() + r * 2 * projected;
    float* row = z_next + r * dim;
    for (int64_t i = 0; i < d; ++i) row[i] = y1_[r * d + i];
    for (int64_t i = 0; i < projected; ++i) {
      const float log_scale = b * std::tanh(sc_raw[i] / b);
      row[d + i] = z_proj_[r * projected + i] * std::exp(log_scale) + sc_raw[projected + i];
    }
  }
}

}  // namespace prospec::core
