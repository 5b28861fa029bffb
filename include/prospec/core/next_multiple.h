// Schedules counted in steps ("every N env steps"): when the next one is due.
#pragma once

#include <cstdint>
#include <limits>

namespace prospec::core {

// The first multiple of `period` after `value`; never (INT64_MAX) for period <= 0.
constexpr int64_t next_multiple(int64_t value, int64_t period) {
  return period > 0 ? (value / period + 1) * period : std::numeric_limits<int64_t>::max();
}

}  // namespace prospec::core
