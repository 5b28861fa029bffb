// One configuration key described once: its section and name, the Config member it reads and
// writes, the values it may take and whether a checkpoint fixes it. The YAML reader and writer,
// validate(), the overrides, the checkpoint compatibility check and the round-trip test all
// walk config_fields(), so a key exists everywhere or nowhere. Its default and its meaning are
// the member's initialiser and comment in config.h. No torch, no YAML here.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "prospec/core/config.h"

namespace prospec::core {

// A field's value, as the member's own type.
using ConfigValue = std::variant<bool, int, int64_t, uint64_t, double, std::string>;

// What a numeric field may hold (an interval, each end open or closed) or what a string field
// may hold (one of `words`). `meaning` explains a special value in error messages.
struct ConfigRange {
  double low = -std::numeric_limits<double>::infinity();
  double high = std::numeric_limits<double>::infinity();
  bool low_open = false, high_open = false;
  std::vector<std::string> words;  // empty: any string
  bool name = false;               // a name: letters, digits and '_' only, not empty
  std::string meaning;             // e.g. "0 = no clipping"

  // "must be in [1, 8], got 0", or nullopt when `value` is allowed.
  std::optional<std::string> problem(const ConfigValue& value) const;
};

ConfigRange at_least(double low, std::string meaning = "");
ConfigRange at_most(double high, std::string meaning = "");
ConfigRange within(double low, double high);         // [low, high]
ConfigRange above_up_to(double low, double high);    // (low, high]
ConfigRange from_below(double low, double high);     // [low, high)
ConfigRange positive();                              // (0, inf)
ConfigRange one_of(std::vector<std::string> words);  // a string from a list
ConfigRange a_name();                                // letters, digits and '_'
ConfigRange any_value();                             // booleans, free ranges

// Whether a checkpoint written under one value can be loaded under another: kMustMatch for
// what defines the stored networks and observations (their sizes, kinds and meaning).
enum class CheckpointRule { kMayDiffer, kMustMatch };

struct ConfigField {
  std::string section, key;
  std::function<ConfigValue(const Config&)> get;
  std::function<void(Config&, const ConfigValue&)> set;
  ConfigRange range;
  CheckpointRule checkpoint = CheckpointRule::kMayDiffer;

  std::string dotted_key() const { return section + "." + key; }
};

// Every key of Config, section by section in the order config files list them.
const std::vector<ConfigField>& config_fields();

// The field named "section.key", or nullptr.
const ConfigField* find_config_field(const std::string& section, const std::string& key);

// `value` as YAML writes it ("true", "0.5", "walker_walk"), for messages.
std::string config_value_text(const ConfigValue& value);

}  // namespace prospec::core
