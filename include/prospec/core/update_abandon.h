// Abandoning a learner update from another thread (or a signal handler): a stop that must not
// wait for an update of many seconds. The update checks its flag between encoder chunks and
// before its first optimiser step, and throws UpdateAbandoned there, so an abandoned update
// changes no weight and no optimiser state (the Learner also puts its random generators back).
// No torch here: the agent's thread code includes it.
#pragma once

#include <atomic>
#include <stdexcept>

namespace prospec::core {

// Thrown out of Learner::update() when its abandon flag was raised: nothing of the update
// happened, and update_count() is unchanged.
class UpdateAbandoned : public std::runtime_error {
 public:
  UpdateAbandoned() : std::runtime_error("learner update abandoned (a stop was requested)") {}
};

// Marks the calling thread as running an update that `flag` may abandon, for the scope's life.
// Scopes nest; the innermost flag is the one checked.
class AbandonScope {
 public:
  explicit AbandonScope(const std::atomic<bool>* flag);
  ~AbandonScope();
  AbandonScope(const AbandonScope&) = delete;
  AbandonScope& operator=(const AbandonScope&) = delete;

 private:
  const std::atomic<bool>* previous_;
};

// Throws UpdateAbandoned when the calling thread's innermost AbandonScope flag is raised (no-op
// outside a scope). Called between encoder chunks (encode_in_chunks) and by the Learner.
void throw_if_abandoned();

}  // namespace prospec::core
