// A learner thread that runs one update at a time up to a limit the acting side sets.
// Reproducible mode: the acting thread raises the limit to the updates due and waits for them
// (wait_for), so updates and replay additions alternate in a fixed order. Asynchronous mode:
// the limit is left open and the thread runs free. pause() returns only once no update is in
// progress, so a checkpoint can be loaded and swapped in meanwhile. No torch in this header.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace prospec::agent {

class BackgroundLearner {
 public:
  // `update` runs one learner update (it may throw: the thread then pauses itself and reports
  // the error; core::UpdateAbandoned instead stops the thread's updates for good, as stop()
  // does, without an error: the update's owner raised its abandon flag to stop at once).
  // `torch_threads` is the intra-op thread count set on the learner thread (the OpenMP count of
  // libtorch here is per thread once each thread sets it).
  BackgroundLearner(std::function<void()> update, int torch_threads, int64_t initial_count);
  ~BackgroundLearner();
  BackgroundLearner(const BackgroundLearner&) = delete;
  BackgroundLearner& operator=(const BackgroundLearner&) = delete;

  // Updates may run while count() < limit.
  void set_limit(int64_t limit);
  // Blocks until count() >= target. False when the learner stopped, failed, was abandoned, is
  // paused or held.
  bool wait_for(int64_t target);
  // Returns once no update runs; none starts until each pause() has had its resume(): pauses
  // nest, so a save inside an evaluation (both pause) does not restart learning when it ends.
  void pause();
  void resume();
  // The user's pause (the node's pause_learning), apart from pause(), which evaluations, saves and
  // loads take and give back: while held no update starts (the one under way ends) and
  // wait_for() returns at once, so acting goes on without learning; the updates owed meanwhile
  // run once released.
  void hold(bool held);
  bool held() const;
  void reset_count(int64_t count);  // after a checkpoint load (call while paused)
  int64_t count() const;
  std::optional<std::string> error() const;
  bool abandoned() const;  // an update was abandoned: no more run
  void stop();             // joins the thread

 private:
  void run(int torch_threads);
  bool may_update() const;  // with mutex_ held

  std::function<void()> update_;
  mutable std::mutex mutex_;
  std::condition_variable wake_, done_;
  int64_t count_ = 0, limit_ = 0;
  int pauses_ = 0;  // pause() calls not yet resumed
  bool held_ = false, busy_ = false, stopping_ = false, abandoned_ = false;
  std::optional<std::string> error_;
  std::thread thread_;
};

}  // namespace prospec::agent
