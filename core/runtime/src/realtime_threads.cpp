#include "realtime_threads.hpp"

#include <cstring>
#include <iostream>

namespace furrow::runtime {

namespace {

void warn_if_unpinned(const char* thread, int cpu, int error) {
  if (error == 0) return;
  std::cerr << "furrow: warning: cannot pin the " << thread << " to CPU " << cpu << " ("
            << std::strerror(error) << "); it runs unpinned\n";
}

}  // namespace

RealtimeThreads::RealtimeThreads(const RunSettings& settings, PreparationWorker* worker,
                                 RunReport& report) {
  if (settings.mode != ClockMode::realtime) return;
  if (settings.realtime_priority > 0) raise_priority(settings, worker, report);
  pin(settings, worker);
}

void RealtimeThreads::raise_priority(const RunSettings& settings, PreparationWorker* worker,
                                     RunReport& report) {
  const pthread_t loop = pthread_self();
  report.realtime_priority_requested = settings.realtime_priority;
  int error = set_fifo_priority(loop, settings.realtime_priority, &saved_);
  if (error == 0 && worker != nullptr) {
    error = set_fifo_priority(worker->native_handle(), settings.realtime_priority, nullptr);
  }
  report.realtime_priority_applied = error == 0;
  if (error == 0) return;
  restore_scheduling(loop, saved_);
  saved_ = {};
  std::cerr << "furrow: warning: cannot run at SCHED_FIFO priority " << settings.realtime_priority
            << " (" << std::strerror(error) << "); continuing with normal scheduling\n";
}

void RealtimeThreads::pin(const RunSettings& settings, PreparationWorker* worker) {
  const pthread_t loop = pthread_self();
  if (settings.loop_cpu >= 0) {
    pinned_ = true;
    (void)pthread_getaffinity_np(loop, sizeof affinity_, &affinity_);
    warn_if_unpinned("loop thread", settings.loop_cpu, pin_to_cpu(loop, settings.loop_cpu));
  }
  if (settings.worker_cpu >= 0 && worker != nullptr) {
    warn_if_unpinned("preparation worker", settings.worker_cpu,
                     pin_to_cpu(worker->native_handle(), settings.worker_cpu));
  }
}

RealtimeThreads::~RealtimeThreads() {
  restore_scheduling(pthread_self(), saved_);
  if (pinned_) (void)pthread_setaffinity_np(pthread_self(), sizeof affinity_, &affinity_);
}

}  // namespace furrow::runtime
