#include "prospec/agent/probe_visualiser.h"

#include <torch/torch.h>

#include <algorithm>

#include "prospec/agent/probe_head.h"
#include "prospec/core/checkpoint.h"
#include "prospec/core/prospective_planner.h"

namespace prospec::agent {

ProbeVisualiser::ProbeVisualiser(const ProbeOptions& options)
    : options_(options), training_(make_head()), acting_(make_head()) {
  acting_->copy_from(*training_);
}

ProbeVisualiser::~ProbeVisualiser() = default;

std::unique_ptr<ProbeHead> ProbeVisualiser::make_head() const {
  return std::make_unique<ProbeHead>(options_.latent_dim, options_.hidden, options_.lr,
                                     options_.seed);
}

Point3 ProbeVisualiser::body_position(const AgentInput& input) const {
  const auto& p = input.body_positions.at(options_.body_index);
  return {p[0], p[1], p[2]};
}

std::vector<float> ProbeVisualiser::targets(const AgentInput& input, bool segment_start) {
  const Point3 p = body_position(input);
  const auto stream = static_cast<size_t>(std::max(0, input.stream));
  if (stream >= previous_x_.size()) previous_x_.resize(stream + 1, 0.0);
  double& previous_x = previous_x_[stream];
  const Point3 before{previous_x, 0.0, 0.0};  // only x enters the velocity
  const Point3 t = probe_target(p, segment_start ? nullptr : &before, options_.control_timestep);
  previous_x = p[0];
  return {static_cast<float>(t[0]), static_cast<float>(t[1]), static_cast<float>(t[2])};
}

double ProbeVisualiser::train(core::Learner& learner) {
  return training_->train_step(learner, options_.batch);
}

void ProbeVisualiser::sync() {
  std::lock_guard<std::mutex> lock(acting_mutex_);
  acting_->copy_from(*training_);
}

std::vector<CandidateTrajectory> ProbeVisualiser::tracks(const core::PlanResult& plan,
                                                         const std::vector<double>& cq,
                                                         const Point3& now) {
  torch::Tensor decoded;
  {
    std::lock_guard<std::mutex> lock(acting_mutex_);
    decoded = acting_->decode(plan.latents).to(torch::kFloat64).contiguous();
  }
  const int64_t k = decoded.size(0), steps = decoded.size(1);
  std::vector<std::vector<Point3>> per_step(k, std::vector<Point3>(steps));
  auto acc = decoded.accessor<double, 3>();
  for (int64_t i = 0; i < k; ++i) {
    for (int64_t j = 0; j < steps; ++j) per_step[i][j] = {acc[i][j][0], acc[i][j][1], acc[i][j][2]};
  }
  auto points = integrate_probe_tracks(per_step, now, options_.control_timestep);
  return rank_candidates(std::move(points), cq, static_cast<int>(plan.best));
}

Point3 ProbeVisualiser::decode(const std::vector<float>& latent) {
  auto z = torch::from_blob(const_cast<float*>(latent.data()),
                            {1, static_cast<int64_t>(latent.size())}, torch::kFloat32);
  torch::Tensor out;
  {
    std::lock_guard<std::mutex> lock(acting_mutex_);
    out = acting_->decode(z).to(torch::kFloat64).contiguous();
  }
  auto acc = out.accessor<double, 2>();
  return {acc[0][0], acc[0][1], acc[0][2]};
}

void ProbeVisualiser::save(const std::filesystem::path& dir) const {
  torch::serialize::OutputArchive archive;
  training_->save(archive);
  core::save_archive(archive, (dir / kFile).string());
}

std::unique_ptr<ProbeHead> ProbeVisualiser::read(const std::filesystem::path& dir) const {
  const auto file = dir / kFile;
  if (!std::filesystem::exists(file)) return nullptr;
  auto head = make_head();
  torch::serialize::InputArchive archive;
  const std::string where = "checkpoint '" + dir.string() + "': " + kFile;
  try {
    archive.load_from(file.string());
  } catch (const std::exception&) {
    // libtorch's own message carries a backtrace: one line naming the file instead.
    throw core::CheckpointError(where + " cannot be read (truncated or corrupt)");
  }
  try {
    head->load(archive);
  } catch (const core::CheckpointError& e) {
    throw core::CheckpointError(where + ": " + e.what());  // names the entry that does not fit
  } catch (const std::exception&) {
    throw core::CheckpointError(where + " cannot be read (truncated or corrupt)");
  }
  return head;
}

void ProbeVisualiser::adopt(std::unique_ptr<ProbeHead> head) {
  training_ = std::move(head);
  sync();
}

}  // namespace prospec::agent
