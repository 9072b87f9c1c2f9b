#pragma once
// A persistent thread that runs one job per tick on request, so the controller's preparation
// can run while the loop thread runs the estimator's. Created at setup; start() and wait()
// only lock a mutex and signal a condition variable, so the tick path never allocates.

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

namespace furrow::runtime {

/// A job is a plain function and its argument: no type erasure that could allocate.
struct WorkerJob {
  void (*run)(void* context) noexcept = nullptr;
  void* context = nullptr;
};

class PreparationWorker {
 public:
  /// Starts the thread with SIGINT/SIGTERM blocked, so signals reach the loop thread.
  PreparationWorker();
  PreparationWorker(const PreparationWorker&) = delete;
  PreparationWorker& operator=(const PreparationWorker&) = delete;
  /// Waits for a running job, then stops and joins the thread.
  ~PreparationWorker();

  /// Hands `job` to the thread. The previous job must have been waited for.
  void start(WorkerJob job) noexcept;
  /// Blocks until the job given to start() has returned; its writes are then visible.
  void wait() noexcept;

  std::thread::native_handle_type native_handle() noexcept { return thread_.native_handle(); }

 private:
  void serve() noexcept;

  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  WorkerJob job_{};
  std::uint64_t started_ = 0;   ///< Jobs handed over.
  std::uint64_t finished_ = 0;  ///< Jobs returned.
  bool stopping_ = false;
  std::thread thread_;  ///< Last: starts after the state above exists.
};

}  // namespace furrow::runtime
