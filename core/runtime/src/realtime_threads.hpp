#pragma once
// SCHED_FIFO and CPU pinning of the loop (and worker) thread for a realtime run, as asked in
// [run]; refusals are warned about once and recorded in the report. The loop thread's
// scheduling and affinity are put back when this object is destroyed.

#include <pthread.h>
#include <sched.h>

#include "furrow/runtime/control_loop.hpp"
#include "preparation_worker.hpp"
#include "realtime_scheduling.hpp"

namespace furrow::runtime {

class RealtimeThreads {
 public:
  RealtimeThreads(const RunSettings& settings, PreparationWorker* worker, RunReport& report);
  ~RealtimeThreads();
  RealtimeThreads(const RealtimeThreads&) = delete;
  RealtimeThreads& operator=(const RealtimeThreads&) = delete;

 private:
  void raise_priority(const RunSettings& settings, PreparationWorker* worker, RunReport& report);
  void pin(const RunSettings& settings, PreparationWorker* worker);

  SavedScheduling saved_{};
  bool pinned_ = false;
  cpu_set_t affinity_{};
};

}  // namespace furrow::runtime
