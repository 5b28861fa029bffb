#include "environment_setup.h"

namespace prospec::tools {

sim::EnvironmentOptions environment_options(const core::Config& config) {
  sim::EnvironmentOptions o;
  o.task = config.env.task;
  o.action_repeat = config.env.action_repeat;
  o.render = config.pixels();
  // Validated by the config (osmesa | egl | auto), so this parse cannot fail.
  o.render_backend = sim::parse_render_backend(config.render.backend);
  o.image_width = o.image_height = config.env.render_size;
  o.camera = config.env.camera;
  o.seed = config.system.seed;
  return o;
}

core::AgentSpec agent_spec(const core::TaskDescription& spec, const core::Config& config) {
  return core::agent_spec(
      spec, config.replay.store_body_positions ? 3 * int64_t(spec.body_names.size()) : 0);
}

core::AgentObservation agent_observation(const sim::TimeStep& ts, bool extras) {
  core::AgentObservation obs{ts.image, ts.state, {}};
  if (extras) {
    for (const auto& p : ts.body_positions) obs.extras.insert(obs.extras.end(), p.begin(), p.end());
  }
  return obs;
}

}  // namespace prospec::tools
