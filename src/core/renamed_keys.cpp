#include "prospec/core/renamed_keys.h"

#include <map>

namespace prospec::core {

std::string renamed_key_hint(const std::string& dotted_key) {
  static const std::map<std::string, std::string> renamed = {
      {"sac.initial_random_steps", "sac.initial_random_env_steps (counts env steps)"},
      {"sac.actor_update_freq", "sac.actor_update_every_updates"},
      {"sac.target_update_freq",
       "sac.critic_target_update_every_updates and sac.encoder_target_update_every_updates"},
      {"prospec.cycle_rampup_end", "prospec.cycle_rampup_end_env_steps (counts env steps)"}};
  const auto it = renamed.find(dotted_key);
  return it == renamed.end() ? "" : "; renamed to " + it->second;
}

}  // namespace prospec::core
