#include "prospec/agent/probe_binding.h"

#include <torch/torch.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "prospec/core/agent.h"

namespace prospec::agent {
namespace {

Latent to_latent(const torch::Tensor& z) {
  auto flat = z.to(torch::kCPU, torch::kFloat32).contiguous().reshape({-1});
  return Latent(flat.data_ptr<float>(), flat.data_ptr<float>() + flat.numel());
}

}  // namespace

int probe_body_index(const core::TaskDescription& task, const std::string& name) {
  if (task.body_names.empty())
    throw std::invalid_argument("probe: the simulator reports no bodies (set probe: false)");
  auto it = name.empty() ? task.body_names.begin()
                         : std::find(task.body_names.begin(), task.body_names.end(), name);
  if (it == task.body_names.end())
    throw std::invalid_argument("probe_body '" + name + "' is not among the simulator's bodies");
  return static_cast<int>(it - task.body_names.begin());
}

std::unique_ptr<ImaginationProbe> make_imagination_probe(const RuntimeOptions& options,
                                                         const core::Config& config,
                                                         const core::TaskDescription& task,
                                                         int streams, core::Agent& agent) {
  ProbeOptions o;
  o.latent_dim = config.network.latent_dim;
  o.hidden = options.probe_hidden;
  o.lr = options.probe_lr;
  o.batch = options.probe_batch;
  o.seed = config.system.seed;
  o.body_index = probe_body_index(task, options.probe_body);
  o.control_timestep = task.control_timestep;
  const int64_t action_dim = task.action_dim;
  return std::make_unique<ImaginationProbe>(
      o, streams,
      [&agent, action_dim](const Latent& z0, const std::vector<std::vector<double>>& actions) {
        auto z = torch::from_blob(const_cast<float*>(z0.data()), {static_cast<int64_t>(z0.size())},
                                  torch::kFloat32);
        std::vector<float> flat;  // one copy, not a tensor index per element
        flat.reserve(actions.size() * action_dim);
        for (const auto& a : actions) flat.insert(flat.end(), a.begin(), a.end());
        auto a = torch::from_blob(flat.data(), {static_cast<int64_t>(actions.size()), action_dim},
                                  torch::kFloat32);
        const Latent rolled = to_latent(agent.imagine(z, a));  // [T+1, D] row-major
        std::vector<Latent> out;
        for (size_t i = 0; i < rolled.size(); i += z0.size())
          out.emplace_back(rolled.begin() + i, rolled.begin() + i + z0.size());
        return out;
      });
}

Latent step_latent(core::Agent& agent, const core::ActResult* result) {
  return to_latent(result && result->latent.defined() ? result->latent : agent.latent_now());
}

}  // namespace prospec::agent
