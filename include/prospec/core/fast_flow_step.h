#pragma once
// One forward step of the flow dynamics (flow_dynamics.h, FlowDynamics::forward) for inference
// on packed weights, W already orthogonalised:
//   z' = W z + B,  y1 = a * exp(sc2(z')) + t2(z'),  y2 = z' * exp(sc1(y1)) + t1(y1)
// with each log-scale soft-clamped to b tanh(raw / b); the same values as FlowDynamics to float
// rounding.

#include <array>
#include <cstdint>
#include <vector>

#include "prospec/core/dense_layer.h"

namespace prospec::core {

class FastFlowStep {
 public:
  // One coupling net: input -> hidden -> 2n (ReLU between), the first n outputs the raw
  // log-scale, the last n the shift.
  using Coupling = std::array<DenseLayer, 2>;

  FastFlowStep() = default;
  // projection: W and B as one layer D -> D-d; action_coupling: z' -> (sc2, t2);
  // latent_coupling: y1 -> (sc1, t1).
  FastFlowStep(DenseLayer projection, Coupling action_coupling, Coupling latent_coupling,
               double scale_bound);

  int64_t latent_dim() const { return projection_.in(); }
  int64_t action_dim() const { return latent_dim() - projection_.out(); }

  // z [rows, D], a [rows, A] -> z_next [rows, D] = [y1, y2].
  void forward(const float* z, const float* a, int64_t rows, float* z_next);

 private:
  // net(input) [rows, 2n] into out_; then (sc, t) of row r are out_[r*2n ...].
  void coupling(const Coupling& net, const float* input, int64_t rows);

  DenseLayer projection_;
  Coupling action_coupling_, latent_coupling_;
  float scale_bound_ = 1;
  std::vector<float> z_proj_, y1_, hidden_, out_;  // scratch, grown on demand
};

}  // namespace prospec::core
