// The run layer's background task (see background_task.hpp).
#include "background_task.hpp"

#include <pthread.h>
#include <sched.h>

#include <utility>

namespace flapir::run::detail {

BackgroundTask::BackgroundTask(Scheduling scheduling)
    : thread_([this, scheduling] { loop(scheduling); }) {}

BackgroundTask::~BackgroundTask() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void BackgroundTask::start(std::function<void()> task, Start when) {
  wait();
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    task_ = std::move(task);
    held_ = when == Start::kOnRelease;
  }
  if (when == Start::kNow) wake_.notify_all();
}

void BackgroundTask::release() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!held_) return;
    held_ = false;
  }
  wake_.notify_all();
}

void BackgroundTask::wait() {
  release();
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return !task_; });
  if (failure_) std::rethrow_exception(std::exchange(failure_, nullptr));
}

bool BackgroundTask::idle() {
  const std::lock_guard<std::mutex> lock(mutex_);
  return !task_;
}

void BackgroundTask::loop(Scheduling scheduling) {
  if (scheduling == Scheduling::kBatch) {
    // A hint: if it is refused, the thread runs as kNormal and nothing else changes.
    sched_param param{};
    param.sched_priority = 0;  // the only priority SCHED_BATCH has
    pthread_setschedparam(pthread_self(), SCHED_BATCH, &param);
  }
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || (task_ && !held_); });
      if (!task_) return;  // stopping, nothing in hand
    }
    // Called outside the lock: start() waits for it to end before replacing it, and the
    // other callers only test it under the lock.
    std::exception_ptr failure;
    try {
      task_();
    } catch (...) {
      failure = std::current_exception();
    }
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      failure_ = failure;
      task_ = nullptr;
    }
    done_.notify_all();
  }
}

}  // namespace flapir::run::detail
