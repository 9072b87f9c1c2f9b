// PreparationWorker: runs each job once on its own thread, publishes the job's writes by the
// time wait() returns, keeps SIGINT/SIGTERM away from itself, and finishes a job in flight
// before it goes away.

#include "preparation_worker.hpp"

#include <gtest/gtest.h>
#include <pthread.h>
#include <signal.h>

#include <chrono>
#include <thread>

namespace furrow::runtime {
namespace {

struct Counter {
  long value = 0;  // Deliberately not atomic: wait() must order the accesses.
  std::thread::id ran_on{};
  static void run(void* self) noexcept {
    auto& counter = *static_cast<Counter*>(self);
    ++counter.value;
    counter.ran_on = std::this_thread::get_id();
  }
};

TEST(PreparationWorker, RunsEachJobOnceOnItsOwnThreadAndPublishesItsWritesByWait) {
  PreparationWorker worker;
  Counter counter;
  for (int i = 0; i < 10000; ++i) {
    worker.start({&Counter::run, &counter});
    worker.wait();
    ASSERT_EQ(counter.value, i + 1);
  }
  EXPECT_NE(counter.ran_on, std::this_thread::get_id());
}

struct SignalMask {
  bool int_blocked = false;
  bool term_blocked = false;
  static void run(void* self) noexcept {
    auto& mask = *static_cast<SignalMask*>(self);
    sigset_t current;
    pthread_sigmask(SIG_BLOCK, nullptr, &current);
    mask.int_blocked = sigismember(&current, SIGINT) == 1;
    mask.term_blocked = sigismember(&current, SIGTERM) == 1;
  }
};

TEST(PreparationWorker, BlocksTheStopSignalsOnItsThreadOnly) {
  SignalMask before;
  SignalMask::run(&before);
  ASSERT_FALSE(before.int_blocked);
  PreparationWorker worker;
  SignalMask on_worker;
  worker.start({&SignalMask::run, &on_worker});
  worker.wait();
  EXPECT_TRUE(on_worker.int_blocked);
  EXPECT_TRUE(on_worker.term_blocked);
  SignalMask after;
  SignalMask::run(&after);
  EXPECT_FALSE(after.int_blocked);  // The creating thread's mask is restored.
  EXPECT_FALSE(after.term_blocked);
}

struct SlowFlag {
  bool done = false;
  static void run(void* self) noexcept {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    static_cast<SlowFlag*>(self)->done = true;
  }
};

TEST(PreparationWorker, FinishesAJobInFlightBeforeItIsDestroyed) {
  SlowFlag flag;
  {
    PreparationWorker worker;
    worker.start({&SlowFlag::run, &flag});
  }
  EXPECT_TRUE(flag.done);
}

}  // namespace
}  // namespace furrow::runtime
