#include "prospec/core/update_abandon.h"

namespace prospec::core {
namespace {

thread_local const std::atomic<bool>* current_flag = nullptr;

}  // namespace

AbandonScope::AbandonScope(const std::atomic<bool>* flag) : previous_(current_flag) {
  current_flag = flag;
}

AbandonScope::~AbandonScope() { current_flag = previous_; }

void throw_if_abandoned() {
  if (current_flag != nullptr && current_flag->load(std::memory_order_relaxed)) {
    throw UpdateAbandoned();
  }
}

}  // namespace prospec::core
