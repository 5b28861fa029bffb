// Imagination checked against what happened. When the planner's chosen candidate starts to run
// at agent step s, its imagined torso track (the probe's decoding, candidate_trajectories.h) is
// kept; as the next t observations of the same episode segment arrive, the true torso positions
// and the encoder's latents of those observations are gathered, and once all t are in:
//  - the realised track (true positions s .. s+t) is handed back beside the imagined one it
//    answers, for drawing;
//  - per horizon step j = 1..t: the distance between imagined and true position (the plan's
//    track; after step 1 the executed actions are re-planned, so this is what a viewer sees, not
//    the model alone); the mean squared error between the dynamics model's open-loop prediction
//    from z_s under the actions actually executed and the encoder's latent z_{s+j} (the model
//    alone); and the same error for the prediction "nothing changes" (z_s itself), the yardstick
//    a model must beat.
// Also the probe's decoding error on real latents of observations it has not trained on yet.
// Errors are averaged until take_errors(). No torch: the model's prediction comes through the
// function given at construction. record()/break_segment() on the acting thread, take_errors()
// from any thread.
#pragma once

#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <vector>

#include "prospec/agent/candidate_trajectories.h"

namespace prospec::agent {

using Latent = std::vector<float>;
// z0 [D], actions (T of [A]) -> T+1 latents, z0 first.
using ImagineFn =
    std::function<std::vector<Latent>(const Latent& z0, const std::vector<std::vector<double>>&)>;

struct RealisedTrack {
  std::vector<Point3> imagined;  // the chosen candidate's track as planned at the start step
  std::vector<Point3> realised;  // the true positions of the start step and the t that followed
};

struct ImaginationErrors {
  std::vector<float> position;      // [j-1]: mean distance imagined vs true position, j = 1..t
  std::vector<float> model_latent;  // [j-1]: mean MSE of the model's open-loop latent
  std::vector<float> still_latent;  // [j-1]: mean MSE of z_s as the prediction of z_{s+j}
  float probe = 0;      // mean squared decoding error on unseen real latents (NaN: none)
  uint32_t checks = 0;  // completed checks averaged
};

class ImaginationCheck {
 public:
  explicit ImaginationCheck(ImagineFn imagine);

  // Agent step n of the open segment: the true position and the real latent of its observation,
  // the action executed on it (empty when none is, e.g. on 'last'), and, when the planner chose
  // that action, the chosen candidate's imagined track (t+1 points, the first the true position).
  // Returns the realised tracks completed by this observation.
  std::vector<RealisedTrack> record(const Point3& position, const Latent& latent,
                                    const std::vector<double>& action,
                                    const std::vector<Point3>* imagined);
  // The probe decoded `decoded` from the latent of an observation whose true targets are
  // `target` (never trained on yet): one sample of its held-out error.
  void probe_sample(const Point3& decoded, const Point3& target);
  // Checks are open: the next observation's position and latent are wanted.
  bool waiting() const { return !open_.empty(); }
  // The segment ended: checks still open can never complete.
  void break_segment() { open_.clear(); }
  // The averages since the last call (empty vectors, NaN probe when nothing was recorded).
  ImaginationErrors take_errors();

 private:
  struct Open {
    std::vector<Point3> imagined;
    std::vector<Point3> realised;
    std::vector<Latent> latents;  // z_s .. (the start's first)
    std::vector<std::vector<double>> actions;
  };
  void complete(const Open& check);
  static void add(std::vector<double>& sum, std::vector<uint32_t>& count, size_t j, double value);

  ImagineFn imagine_;
  std::vector<Open> open_;
  std::mutex mutex_;  // the sums below
  std::vector<double> position_sum_, model_sum_, still_sum_;
  std::vector<uint32_t> position_n_, model_n_, still_n_;
  double probe_sum_ = 0;
  uint32_t probe_n_ = 0, checks_ = 0;
};

}  // namespace prospec::agent
