// The loop's tick path allocates nothing after the first tick (which opens the log), in the
// serial and the parallel preparation order, and on ticks that switch to a fallback controller
// and back, so a realtime tick never waits on the heap.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "allocation_counter.hpp"
#include "loop_test_doubles.hpp"

namespace {
std::atomic<bool>& counting = furrow::testing::allocation_gate;
std::atomic<long>& allocations = furrow::testing::gated_allocations;
}  // namespace

namespace furrow::testing {
namespace {

constexpr int kTicks = 51;

std::atomic<int> counted_reads{0};

/// Counts from the second tick's read up to the last tick's read: ticks 1 .. 49 entirely.
void count_ticks(int read_number) noexcept {
  if (read_number == 2) counting = true;
  if (read_number == kTicks) counting = false;
  if (counting.load()) ++counted_reads;
}

/// The same window, with one allocation of the driver's own per tick: the counter's control.
void count_ticks_and_allocate(int read_number) noexcept {
  count_ticks(read_number);
  ::operator delete(::operator new(sizeof(double) * static_cast<std::size_t>(read_number)));
}

/// With `chain`, the primary fails on its calls 20 .. 29 and a fallback controller takes over:
/// switches to it and back, its warm feedback and preparation on every tick.
long allocations_in_ticks(bool parallel_prepare, rt::ClockMode mode, const std::string& name,
                          void (*on_read)(int) noexcept = &count_ticks, bool chain = false) {
  LoopDoubles doubles(10.0);
  PreparingController fallback;
  doubles.hardware.on_read = on_read;
  // Stale reads in the middle exercise the watchdog and the fallback path too.
  doubles.hardware.fresh_until_s = 4.0;
  doubles.hardware.fresh_again_from_s = 4.6;
  doubles.hardware.stale_status = rt::TickStatus::failed("no fresh packet");
  rt::RunSettings settings = quiet_settings(mode == rt::ClockMode::realtime ? 0.01 : 0.2,
                                            mode == rt::ClockMode::realtime ? 0.5 : 10.0);
  settings.parallel_prepare = parallel_prepare;
  settings.mode = mode;
  rt::LoopParticipants parts = doubles.participants();
  if (chain) {
    doubles.controller.fault_from_tick = 20;
    doubles.controller.fault_until_tick = 30;
    settings.max_fallback_share = 1.0;  // 13 of 51 ticks off the primary: the point here.
    parts.controller_fallbacks.push_back({&fallback, "controller.fallback", "test_fb"});
  }
  rt::ControlLoop loop(settings, std::move(parts));
  const std::atomic<bool> stop{false};
  allocations = 0;
  counted_reads = 0;
  const rt::RunReport report = loop.run(log_path_for(name), stop);
  counting = false;
  EXPECT_EQ(report.outcome, rt::RunOutcome::completed) << report.message;
  EXPECT_EQ(report.ticks, static_cast<std::uint64_t>(kTicks));
  EXPECT_EQ(counted_reads.load(), kTicks - 2);  // Reads 2 .. 50 ran inside the window.
  if (chain) {
    // To the hold on the stale reads (ticks 20 .. 22), to the fallback on the primary's failed
    // calls 20 .. 29 (ticks 23 .. 32), back to the primary.
    EXPECT_EQ(report.controller_switches, 3u);
    EXPECT_EQ(report.fallback_controllers.at(0).ticks, 10u);
    EXPECT_EQ(fallback.feedbacks, doubles.controller.feedbacks);
  }
  return allocations.load();
}

TEST(ControlLoopTickPath, TheCounterSeesAnAllocationInEveryCountedTick) {
  // Reads 2 .. 50 allocate once each.
  EXPECT_EQ(
      allocations_in_ticks(false, rt::ClockMode::fast, "alloc_control", &count_ticks_and_allocate),
      kTicks - 2);
}

TEST(ControlLoopTickPath, SerialPreparationsAllocateNothingAfterTheFirstTick) {
  EXPECT_EQ(allocations_in_ticks(false, rt::ClockMode::fast, "alloc_serial"), 0);
}

TEST(ControlLoopTickPath, ParallelPreparationsAllocateNothingAfterTheFirstTick) {
  EXPECT_EQ(allocations_in_ticks(true, rt::ClockMode::fast, "alloc_parallel"), 0);
}

TEST(ControlLoopTickPath, RealtimeTicksAllocateNothingAfterTheFirstTick) {
  EXPECT_EQ(allocations_in_ticks(true, rt::ClockMode::realtime, "alloc_realtime"), 0);
}

TEST(ControlLoopTickPath, TicksThatSwitchToAFallbackControllerAndBackAllocateNothing) {
  EXPECT_EQ(
      allocations_in_ticks(false, rt::ClockMode::fast, "alloc_chain_serial", &count_ticks, true),
      0);
  EXPECT_EQ(
      allocations_in_ticks(true, rt::ClockMode::fast, "alloc_chain_parallel", &count_ticks, true),
      0);
}

// Negative control: the counter this file relies on sees a dynamic Eigen temporary, the
// regression a tick path is most likely to bring, so the tests above can fail.
TEST(ControlLoopTickPathNegativeControl, TheCounterSeesAnEigenTemporary) {
  EXPECT_GT(::furrow::testing::gated_allocations_of_an_eigen_temporary(), 0);
}

}  // namespace
}  // namespace furrow::testing
