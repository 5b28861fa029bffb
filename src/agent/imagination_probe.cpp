// ImaginationProbe: the probe and the imagination check behind one part of the runtime.
#include "prospec/agent/imagination_probe.h"

#include <stdexcept>
#include <string>
#include <utility>

#include "prospec/agent/probe_head.h"

namespace prospec::agent {

ImaginationProbe::ImaginationProbe(const ProbeOptions& options, int streams, ImagineFn imagine)
    : probe_(options), imagination_(std::move(imagine)) {
  if (streams < 1) throw std::invalid_argument("ImaginationProbe: needs at least one stream");
  steps_.resize(static_cast<size_t>(streams));
}

ImaginationProbe::~ImaginationProbe() = default;

std::vector<float> ImaginationProbe::step_targets(const AgentInput& input, bool segment_start) {
  auto& step = steps_.at(static_cast<size_t>(input.stream));
  step.targets = probe_.targets(input, segment_start);
  return step.targets;
}

void ImaginationProbe::set_step_targets_valid(int stream, bool valid) {
  steps_.at(static_cast<size_t>(stream)).valid = valid;
}

void ImaginationProbe::break_segment(int stream) {
  if (stream == 0) imagination_.break_segment();
}

double ImaginationProbe::train(core::Learner& learner) { return probe_.train(learner); }

void ImaginationProbe::sync() { probe_.sync(); }

std::vector<CandidateTrajectory> ImaginationProbe::tracks(const AgentInput& input,
                                                          const core::PlanResult& plan,
                                                          const std::vector<double>& cq) {
  if (input.stream != 0) return {};
  return probe_.tracks(plan, cq, probe_.body_position(input));
}

void ImaginationProbe::check(const AgentInput& input, bool planned, bool held_out,
                             const std::function<Latent()>& latent, Decision& d) {
  if (input.stream != 0) return;
  const auto& step = steps_[0];
  const bool sample_probe = step.valid && held_out;
  if (!planned && !sample_probe && !imagination_.waiting()) return;
  const Latent z = latent();
  if (sample_probe) {
    imagination_.probe_sample(probe_.decode(z),
                              {step.targets[0], step.targets[1], step.targets[2]});
  }
  const std::vector<Point3>* chosen = nullptr;
  for (const auto& c : d.candidates) {
    if (c.chosen) chosen = &c.points;
  }
  d.realised = imagination_.record(probe_.body_position(input), z,
                                   input.last ? std::vector<double>{} : d.action, chosen);
}

ImaginationErrors ImaginationProbe::take_errors() { return imagination_.take_errors(); }

void ImaginationProbe::save(const std::filesystem::path& dir) const { probe_.save(dir); }

std::unique_ptr<ProbeHead> ImaginationProbe::read(const std::filesystem::path& dir) const {
  return probe_.read(dir);
}

void ImaginationProbe::adopt(std::unique_ptr<ProbeHead> head) { probe_.adopt(std::move(head)); }

}  // namespace prospec::agent
