#pragma once
// Thread scheduling for realtime runs: SCHED_FIFO priority and CPU pinning through pthreads.
// Setup-time calls; each returns 0 or the errno so the caller decides how to report it.

#include <pthread.h>
#include <sched.h>

namespace furrow::runtime {

/// A thread's policy and priority before they were changed, to put them back.
struct SavedScheduling {
  bool saved = false;
  int policy = SCHED_OTHER;
  sched_param parameters{};
};

/// SCHED_FIFO at `priority` (1..99); fills `saved` first when given. Returns 0 or the errno
/// (EPERM without CAP_SYS_NICE or an RLIMIT_RTPRIO that allows it).
int set_fifo_priority(pthread_t thread, int priority, SavedScheduling* saved) noexcept;

/// Puts back what set_fifo_priority() saved; does nothing when nothing was saved.
void restore_scheduling(pthread_t thread, const SavedScheduling& saved) noexcept;

/// Lets `thread` run on `cpu` only. Returns 0 or the errno (EINVAL for a CPU not available).
int pin_to_cpu(pthread_t thread, int cpu) noexcept;

}  // namespace furrow::runtime
