#include "prospec/agent/background_learner.h"

#include <ATen/Parallel.h>

#include <exception>

#include "prospec/core/error_text.h"
#include "prospec/core/update_abandon.h"

namespace prospec::agent {

BackgroundLearner::BackgroundLearner(std::function<void()> update, int torch_threads,
                                     int64_t initial_count)
    : update_(std::move(update)), count_(initial_count), limit_(initial_count) {
  thread_ = std::thread([this, torch_threads] { run(torch_threads); });
}

BackgroundLearner::~BackgroundLearner() { stop(); }

bool BackgroundLearner::may_update() const {
  return !stopping_ && pauses_ == 0 && !held_ && !abandoned_ && !error_ && count_ < limit_;
}

void BackgroundLearner::run(int torch_threads) {
  // Set on this thread: libtorch's OpenMP pool size is a per-thread setting here.
  at::set_num_threads(torch_threads);
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stopping_ || may_update(); });
    if (stopping_) break;
    busy_ = true;
    lock.unlock();
    std::optional<std::string> failure;
    bool abandoned = false;
    try {
      update_();
    } catch (const core::UpdateAbandoned&) {
      abandoned = true;
    } catch (const std::exception& e) {
      failure = "learner update failed: " + core::error_text(e);
    }
    lock.lock();
    busy_ = false;
    if (abandoned) {
      abandoned_ = true;
    } else if (failure) {
      error_ = failure;
    } else {
      ++count_;
    }
    done_.notify_all();
  }
  busy_ = false;
  done_.notify_all();
}

void BackgroundLearner::set_limit(int64_t limit) {
  std::lock_guard<std::mutex> lock(mutex_);
  limit_ = limit;
  wake_.notify_all();
}

bool BackgroundLearner::wait_for(int64_t target) {
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] {
    return count_ >= target || stopping_ || abandoned_ || error_ || pauses_ > 0 || held_;
  });
  return count_ >= target;
}

void BackgroundLearner::pause() {
  std::unique_lock<std::mutex> lock(mutex_);
  ++pauses_;
  done_.notify_all();  // a waiting acting thread must not wait on a paused learner
  done_.wait(lock, [this] { return !busy_; });
}

void BackgroundLearner::resume() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (pauses_ > 0) --pauses_;
  if (pauses_ == 0) wake_.notify_all();
}

void BackgroundLearner::hold(bool held) {
  std::lock_guard<std::mutex> lock(mutex_);
  held_ = held;
  done_.notify_all();  // a waiting acting thread goes on
  wake_.notify_all();  // a released learner starts on what is owed
}

bool BackgroundLearner::held() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return held_;
}

void BackgroundLearner::reset_count(int64_t count) {
  std::lock_guard<std::mutex> lock(mutex_);
  count_ = count;
  limit_ = count;
  error_.reset();
}

int64_t BackgroundLearner::count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return count_;
}

bool BackgroundLearner::abandoned() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return abandoned_;
}

std::optional<std::string> BackgroundLearner::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

void BackgroundLearner::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    wake_.notify_all();
    done_.notify_all();
  }
  if (thread_.joinable()) thread_.join();
}

}  // namespace prospec::agent
