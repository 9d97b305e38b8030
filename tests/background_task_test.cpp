// The run layer's background task: tasks in order, one at a time, failures rethrown once,
// idle() while no task is in hand, the thread's scheduling policy.
#include "background_task.hpp"

#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

using flapir::run::detail::BackgroundTask;

TEST(BackgroundTask, RunsTasksInOrderOneAtATimeOffTheCallingThread) {
  std::vector<int> order;
  std::atomic<int> running{0};
  bool overlapped = false, on_caller = false;
  const std::thread::id caller = std::this_thread::get_id();
  {
    BackgroundTask task;
    for (int i = 0; i < 5; ++i)
      task.start([&, i] {
        overlapped = overlapped || running.fetch_add(1) != 0;
        on_caller = on_caller || std::this_thread::get_id() == caller;
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        order.push_back(i);
        running.fetch_sub(1);
      });
    task.wait();
    EXPECT_EQ(order.size(), 5u);  // wait() returned after the last task
  }
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_FALSE(overlapped);
  EXPECT_FALSE(on_caller);
}

// The policy of the thread a task runs on (the writer's: SCHED_BATCH; by default the
// caller's normal one).
TEST(BackgroundTask, ABatchTaskRunsOnASchedBatchThread) {
  const auto policy_of_task = [](BackgroundTask& task) {
    int policy = -1;
    task.start([&] {
      sched_param param{};
      pthread_getschedparam(pthread_self(), &policy, &param);
    });
    task.wait();
    return policy;
  };
  BackgroundTask batch(BackgroundTask::Scheduling::kBatch), normal;
  EXPECT_EQ(policy_of_task(batch), SCHED_BATCH);
  EXPECT_EQ(policy_of_task(normal), SCHED_OTHER);
}

TEST(BackgroundTask, AFailureIsRethrownOnceAndTheNextTaskIsNotStartedOnIt) {
  BackgroundTask task;
  task.start([] { throw std::runtime_error("cannot write fitness.csv: No space left on device"); });
  bool ran = false;
  try {
    task.start([&] { ran = true; });
    FAIL() << "start() did not rethrow the failure of the task before";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "cannot write fitness.csv: No space left on device");
  }
  task.wait();  // rethrown once only
  EXPECT_FALSE(ran);
  task.start([&] { ran = true; });
  task.wait();
  EXPECT_TRUE(ran);
}

TEST(BackgroundTask, TheDestructorLetsTheTaskInHandEnd) {
  bool ended = false;
  {
    BackgroundTask task;
    task.start([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      ended = true;
    });
  }
  EXPECT_TRUE(ended);
}

TEST(BackgroundTask, IsIdleUntilATaskIsGivenAndOnceItHasEnded) {
  BackgroundTask task;
  EXPECT_TRUE(task.idle());
  std::atomic<bool> release{false};
  task.start([&] {
    while (!release.load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  });
  EXPECT_FALSE(task.idle());
  release.store(true);
  task.wait();
  EXPECT_TRUE(task.idle());
}

// A task given kOnRelease does not start until release(), wait() or the destructor starts
// it; release() without such a task does nothing.
TEST(BackgroundTask, AHeldTaskStartsAtReleaseOrWaitOrTheDestructor) {
  std::atomic<int> runs{0};
  BackgroundTask task;
  task.release();  // nothing held: nothing happens
  task.start([&] { runs.fetch_add(1); }, BackgroundTask::Start::kOnRelease);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(runs.load(), 0);  // held for 50 ms
  EXPECT_FALSE(task.idle());
  task.release();
  for (int i = 0; i < 5000 && runs.load() == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_EQ(runs.load(), 1);  // released: ran without a wait()
  task.start([&] { runs.fetch_add(1); }, BackgroundTask::Start::kOnRelease);
  task.wait();  // releases it
  EXPECT_EQ(runs.load(), 2);
  {
    BackgroundTask last;
    last.start([&] { runs.fetch_add(1); }, BackgroundTask::Start::kOnRelease);
  }
  EXPECT_EQ(runs.load(), 3);
}
