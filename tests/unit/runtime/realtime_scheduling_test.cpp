// [run] realtime_priority: SCHED_FIFO for the loop and the worker when the process may have
// it; when it may not (EPERM), one warning and the run goes on with normal scheduling.
// [run] loop_cpu: the loop thread runs on that CPU for the run and is unpinned afterwards.

#include <gtest/gtest.h>
#include <linux/capability.h>
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>

#include <cstdlib>
#include <iostream>

#include "loop_test_doubles.hpp"

namespace furrow::testing {
namespace {

/// Takes SCHED_FIFO away from this process: CAP_SYS_NICE dropped, RLIMIT_RTPRIO set to 0.
bool forbid_realtime_scheduling() {
  __user_cap_header_struct header{_LINUX_CAPABILITY_VERSION_3, 0};
  __user_cap_data_struct data[2]{};
  if (syscall(SYS_capget, &header, data) != 0) return false;
  const unsigned bit = 1u << (CAP_SYS_NICE % 32);
  data[CAP_SYS_NICE / 32].effective &= ~bit;
  data[CAP_SYS_NICE / 32].permitted &= ~bit;
  data[CAP_SYS_NICE / 32].inheritable &= ~bit;
  if (syscall(SYS_capset, &header, data) != 0) return false;
  const rlimit none{0, 0};
  return setrlimit(RLIMIT_RTPRIO, &none) == 0;
}

/// Exit code 0 when the run completed, asked for priority 10 and was refused it.
int run_refused_realtime_priority() {
  if (!forbid_realtime_scheduling()) return 2;
  LoopDoubles doubles(0.2);
  rt::RunSettings settings = quiet_settings(0.05, 0.2);
  settings.mode = rt::ClockMode::realtime;
  settings.realtime_priority = 10;
  settings.parallel_prepare = true;
  rt::ControlLoop loop(settings, doubles.participants());
  const std::atomic<bool> stop{false};
  const rt::RunReport report = loop.run(log_path_for("priority_refused"), stop);
  std::cerr.flush();
  if (report.outcome != rt::RunOutcome::completed || report.ticks != 5u) return 3;
  if (report.realtime_priority_requested != 10 || report.realtime_priority_applied) return 4;
  return 0;
}

TEST(RealtimePriority, ARefusedPriorityIsWarnedAboutOnceAndTheRunCompletes) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  // The run happens in a child process, so the capability drop does not leak into other tests.
  EXPECT_EXIT(std::exit(run_refused_realtime_priority()), ::testing::ExitedWithCode(0),
              "^furrow: warning: cannot run at SCHED_FIFO priority 10 \\(Operation not "
              "permitted\\); continuing with normal scheduling\n$");
}

TEST(RealtimePriority, FastModeLeavesTheSchedulingAlone) {
  LoopDoubles doubles(0.4);
  rt::RunSettings settings = quiet_settings(0.2, 0.4);
  settings.realtime_priority = 10;
  rt::ControlLoop loop(settings, doubles.participants());
  const std::atomic<bool> stop{false};
  const rt::RunReport report = loop.run(log_path_for("priority_fast"), stop);
  ASSERT_EQ(report.outcome, rt::RunOutcome::completed) << report.message;
  EXPECT_EQ(report.realtime_priority_requested, 0);
  EXPECT_FALSE(report.realtime_priority_applied);
}

std::atomic<int> pinned_cpu{-1};
std::atomic<int> reads_on_pinned_cpu{0};
std::atomic<int> reads_elsewhere{0};

void record_cpu(int) noexcept {
  (sched_getcpu() == pinned_cpu.load() ? reads_on_pinned_cpu : reads_elsewhere)++;
}

TEST(CpuPinning, TheLoopThreadRunsOnItsCpuDuringTheRunOnly) {
  cpu_set_t before;
  ASSERT_EQ(pthread_getaffinity_np(pthread_self(), sizeof before, &before), 0);
  for (int cpu = CPU_SETSIZE - 1; cpu >= 0; --cpu) {
    if (CPU_ISSET(cpu, &before)) pinned_cpu = cpu;  // The lowest CPU this test may use.
  }
  LoopDoubles doubles(0.2);
  doubles.hardware.on_read = &record_cpu;
  rt::RunSettings settings = quiet_settings(0.05, 0.2);
  settings.mode = rt::ClockMode::realtime;
  settings.loop_cpu = pinned_cpu.load();
  settings.worker_cpu = pinned_cpu.load();
  settings.parallel_prepare = true;
  rt::ControlLoop loop(settings, doubles.participants());
  const std::atomic<bool> stop{false};
  ::testing::internal::CaptureStderr();
  const rt::RunReport report = loop.run(log_path_for("pinned"), stop);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  ASSERT_EQ(report.outcome, rt::RunOutcome::completed) << report.message;
  EXPECT_EQ(reads_on_pinned_cpu.load(), 5);  // Every read ran on the pinned CPU.
  EXPECT_EQ(reads_elsewhere.load(), 0);
  cpu_set_t after;
  ASSERT_EQ(pthread_getaffinity_np(pthread_self(), sizeof after, &after), 0);
  EXPECT_TRUE(CPU_EQUAL(&before, &after));
}

TEST(CpuPinning, ACpuThatCannotBeUsedIsWarnedAboutAndTheRunGoesOn) {
  LoopDoubles doubles(0.2);
  rt::RunSettings settings = quiet_settings(0.05, 0.2);
  settings.mode = rt::ClockMode::realtime;
  settings.loop_cpu = 1023;  // Beyond any CPU this machine has.
  rt::ControlLoop loop(settings, doubles.participants());
  const std::atomic<bool> stop{false};
  ::testing::internal::CaptureStderr();
  const rt::RunReport report = loop.run(log_path_for("pin_refused"), stop);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(),
            "furrow: warning: cannot pin the loop thread to CPU 1023 (Invalid argument); it "
            "runs unpinned\n");
  EXPECT_EQ(report.outcome, rt::RunOutcome::completed) << report.message;
}

}  // namespace
}  // namespace furrow::testing
