#include "realtime_scheduling.hpp"

#include <cerrno>

namespace furrow::runtime {

int set_fifo_priority(pthread_t thread, int priority, SavedScheduling* saved) noexcept {
  if (saved != nullptr) {
    saved->saved = pthread_getschedparam(thread, &saved->policy, &saved->parameters) == 0;
  }
  sched_param parameters{};
  parameters.sched_priority = priority;
  const int error = pthread_setschedparam(thread, SCHED_FIFO, &parameters);
  if (error != 0 && saved != nullptr) saved->saved = false;  // Nothing changed.
  return error;
}

void restore_scheduling(pthread_t thread, const SavedScheduling& saved) noexcept {
  if (saved.saved) (void)pthread_setschedparam(thread, saved.policy, &saved.parameters);
}

int pin_to_cpu(pthread_t thread, int cpu) noexcept {
  if (cpu < 0 || cpu >= CPU_SETSIZE) return EINVAL;
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(thread, sizeof set, &set);
}

}  // namespace furrow::runtime
