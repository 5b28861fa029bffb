// Where the imagination puts the probe body against where the same actions take it: issue 26's
// "imagined position error", measured by prospec_planner_check. The probe is the node's
// (probe_head.h: the same MLP, the same targets {vx, y, z} and the same integration into a track
// as rviz's imagined trajectories), fitted here on real latents of episodes played before the
// scored ones, so that every scored step is held out. At a scored step each candidate's imagined
// latents z_hat_0..t are decoded and integrated from the body's true position into a track; its
// error at step j is the distance to where a_0..a_{j-1} really took the body. The same decoding
// of the real latents z_0..t gives the share of that error that is the probe's own.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "prospec/agent/agent_runtime.h"
#include "prospec/agent/candidate_trajectories.h"

namespace prospec::agent {
class ProbeHead;
}

namespace prospec::tools {

using agent::Point3;

// The distance at each step j = 1..n-1 between the track that `decoded` (decoded[j] = {vx, y,
// z}; at least n of them) integrates to from positions[0] (integrate_probe_tracks) and
// positions[j], n = positions.size().
std::vector<double> track_errors(const std::vector<Point3>& decoded,
                                 const std::vector<Point3>& positions, double control_timestep);

class PositionCheck {
 public:
  struct Options {
    // The node's probe: its width, Adam rate and batch (pairs per fitting step).
    int hidden = agent::RuntimeOptions{}.probe_hidden;
    double lr = agent::RuntimeOptions{}.probe_lr;
    int batch = agent::RuntimeOptions{}.probe_batch;
    int steps = 5000;   // fitting steps
    uint64_t seed = 1;  // the probe's minibatches
  };
  PositionCheck(int64_t latent_dim, double control_timestep, const Options& options);
  ~PositionCheck();

  // One training pair: a real latent [D] and the body's position now and one agent step before
  // (nullptr at an episode's start: vx is then 0, as the node's probe has it).
  void add(const torch::Tensor& latent, const Point3& now, const Point3* before);
  int64_t pairs() const { return static_cast<int64_t>(latents_.size()); }
  // Fits the probe on minibatches of the pairs (options.steps of them) and returns the MSE over
  // all pairs after it. Throws std::logic_error without pairs.
  double fit();
  bool fitted() const { return fitted_; }

  struct Errors {
    std::vector<double> imagined;  // j = 1..n-1: the imagined track's distance (m)
    std::vector<double> real;      // the real latents' decoded track's distance (the probe's)
    double probe_mse = 0;          // the decoding's MSE on z_1..z_{n-1} against their targets
  };
  // imagined: [t+1, D], z_hat_0 = z_0; real: the latents of what the same actions led to, z_0
  // first; positions: the body's positions there (as many as real, at least 2). Throws
  // std::logic_error before fit() and std::invalid_argument on mismatched sizes.
  Errors measure(const torch::Tensor& imagined, const std::vector<torch::Tensor>& real,
                 const std::vector<Point3>& positions);

 private:
  std::vector<Point3> decode(const torch::Tensor& latents);  // [n, D] -> n x {vx, y, z}

  double control_timestep_;
  Options options_;
  std::unique_ptr<agent::ProbeHead> head_;
  std::vector<torch::Tensor> latents_;
  std::vector<Point3> targets_;
  bool fitted_ = false;
};

}  // namespace prospec::tools
