#include "preparation_worker.hpp"

#include <pthread.h>
#include <signal.h>

namespace furrow::runtime {

namespace {

/// Blocks SIGINT/SIGTERM in the calling thread for its lifetime and restores the mask after:
/// a thread created meanwhile inherits the blocked mask.
class BlockedStopSignals {
 public:
  BlockedStopSignals() noexcept {
    sigset_t stop_signals;
    sigemptyset(&stop_signals);
    sigaddset(&stop_signals, SIGINT);
    sigaddset(&stop_signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &stop_signals, &previous_);
  }
  ~BlockedStopSignals() { pthread_sigmask(SIG_SETMASK, &previous_, nullptr); }
  BlockedStopSignals(const BlockedStopSignals&) = delete;
  BlockedStopSignals& operator=(const BlockedStopSignals&) = delete;

 private:
  sigset_t previous_{};
};

std::thread start_with_stop_signals_blocked(PreparationWorker* worker, void (*serve)(void*)) {
  const BlockedStopSignals blocked;
  return std::thread(serve, worker);
}

}  // namespace

PreparationWorker::PreparationWorker()
    : thread_(start_with_stop_signals_blocked(
          this, [](void* self) { static_cast<PreparationWorker*>(self)->serve(); })) {}

PreparationWorker::~PreparationWorker() {
  {
    std::unique_lock lock(mutex_);
    done_.wait(lock, [&] { return finished_ == started_; });
    stopping_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

void PreparationWorker::start(WorkerJob job) noexcept {
  {
    const std::lock_guard lock(mutex_);
    job_ = job;
    ++started_;
  }
  wake_.notify_one();
}

void PreparationWorker::wait() noexcept {
  std::unique_lock lock(mutex_);
  done_.wait(lock, [&] { return finished_ == started_; });
}

void PreparationWorker::serve() noexcept {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stopping_ || finished_ != started_; });
    if (finished_ == started_) return;  // Stopping with nothing left to run.
    const WorkerJob job = job_;
    lock.unlock();
    job.run(job.context);
    lock.lock();
    ++finished_;
    done_.notify_one();
  }
}

}  // namespace furrow::runtime
