#include "position_check.h"

#include <cmath>
#include <stdexcept>

#include "prospec/agent/probe_head.h"
#include "prospec/core/generators.h"

namespace prospec::tools {
namespace {

torch::Tensor to_tensor(const std::vector<Point3>& points) {
  auto t = torch::empty({static_cast<int64_t>(points.size()), 3}, torch::kFloat32);
  auto a = t.accessor<float, 2>();
  for (size_t i = 0; i < points.size(); ++i) {
    for (int c = 0; c < 3; ++c) a[i][c] = static_cast<float>(points[i][c]);
  }
  return t;
}

}  // namespace

std::vector<double> track_errors(const std::vector<Point3>& decoded,
                                 const std::vector<Point3>& positions, double control_timestep) {
  if (positions.empty() || decoded.size() < positions.size()) {
    throw std::invalid_argument("track_errors: fewer decoded steps than positions");
  }
  const std::vector<Point3> steps(decoded.begin(), decoded.begin() + positions.size());
  const auto track = agent::integrate_probe_tracks({steps}, positions[0], control_timestep)[0];
  std::vector<double> errors;
  for (size_t j = 1; j < positions.size(); ++j)
    errors.push_back(agent::distance(track[j], positions[j]));
  return errors;
}

PositionCheck::PositionCheck(int64_t latent_dim, double control_timestep, const Options& options)
    : control_timestep_(control_timestep),
      options_(options),
      head_(std::make_unique<agent::ProbeHead>(latent_dim, options.hidden, options.lr,
                                               options.seed)) {
  if (options.steps < 1 || options.batch < 1) {
    throw std::invalid_argument("PositionCheck: fitting steps and batch must be >= 1");
  }
}

PositionCheck::~PositionCheck() = default;

void PositionCheck::add(const torch::Tensor& latent, const Point3& now, const Point3* before) {
  latents_.push_back(latent.detach().to(torch::kCPU, torch::kFloat32).reshape({-1}));
  targets_.push_back(agent::probe_target(now, before, control_timestep_));
}

double PositionCheck::fit() {
  if (latents_.empty()) throw std::logic_error("PositionCheck: no pairs to fit the probe on");
  const auto z = torch::stack(latents_);
  const auto y = to_tensor(targets_);
  // Its own stream, as the node's probe has: the minibatches do not depend on anything else.
  auto generator = core::make_generator(options_.seed, core::GeneratorRole::kProbe);
  for (int s = 0; s < options_.steps; ++s) {
    const auto index = torch::randint(z.size(0), {options_.batch}, generator, torch::kLong);
    head_->fit_step(z.index_select(0, index), y.index_select(0, index));
  }
  fitted_ = true;
  return torch::mse_loss(head_->decode(z), y).item<double>();
}

std::vector<Point3> PositionCheck::decode(const torch::Tensor& latents) {
  const auto d = head_->decode(latents).contiguous();
  const auto a = d.accessor<float, 2>();
  std::vector<Point3> out(d.size(0));
  for (int64_t i = 0; i < d.size(0); ++i) out[i] = {a[i][0], a[i][1], a[i][2]};
  return out;
}

PositionCheck::Errors PositionCheck::measure(const torch::Tensor& imagined,
                                             const std::vector<torch::Tensor>& real,
                                             const std::vector<Point3>& positions) {
  if (!fitted_) throw std::logic_error("PositionCheck: measure() before fit()");
  if (real.size() != positions.size() || real.size() < 2 ||
      imagined.size(0) < static_cast<int64_t>(real.size())) {
    throw std::invalid_argument("PositionCheck: latents and positions of different lengths");
  }
  std::vector<torch::Tensor> flat;
  for (const auto& z : real) flat.push_back(z.to(torch::kCPU, torch::kFloat32).reshape({-1}));
  const auto real_decoded = decode(torch::stack(flat));
  Errors e;
  e.imagined = track_errors(decode(imagined), positions, control_timestep_);
  e.real = track_errors(real_decoded, positions, control_timestep_);
  double sum = 0;
  for (size_t j = 1; j < positions.size(); ++j) {
    const auto target = agent::probe_target(positions[j], &positions[j - 1], control_timestep_);
    for (int c = 0; c < 3; ++c) sum += std::pow(real_decoded[j][c] - target[c], 2);
  }
  e.probe_mse = sum / (3.0 * double(positions.size() - 1));
  return e;
}

}  // namespace prospec::tools
