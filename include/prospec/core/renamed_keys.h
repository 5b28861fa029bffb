// Config keys renamed when their unit was made explicit: an old config's unknown key is told
// its new name. Read by the config parser (config.cpp) and its overrides. No torch.
#pragma once

#include <string>

namespace prospec::core {

// "; renamed to <new key> ..." for a renamed dotted key ("sac.initial_random_steps"), else "".
std::string renamed_key_hint(const std::string& dotted_key);

}  // namespace prospec::core
