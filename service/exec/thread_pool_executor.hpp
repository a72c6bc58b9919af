#pragma once
/// The default executor: N worker threads in this process, one simulation each.

#include <atomic>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "service/exec/executor.hpp"

namespace soilcal::service {

class ThreadPoolExecutor final : public Executor {
 public:
  /// `runner` is run_point by default; workers = 0 means one per hardware thread.
  using Runner = std::function<PointResult(const PointJob&, const ProgressSink&, const std::atomic<bool>&)>;
  explicit ThreadPoolExecutor(int workers = 0, Runner runner = run_point);
  ~ThreadPoolExecutor() override;

  int free_slots() const override;
  void submit(PointJob job) override;
  std::vector<PointResult> take_results() override;
  std::vector<ProgressUpdate> take_progress() override;
  void cancel(std::int64_t run_id) override;
  int in_flight() const override;
  int workers() const { return static_cast<int>(threads_.size()); }

 private:
  void work();

  Runner runner_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<PointJob> queue_;
  std::map<std::int64_t, std::shared_ptr<std::atomic<bool>>> cancel_flags_;  // submitted, not yet returned
  std::vector<PointResult> results_;
  std::map<std::int64_t, ProgressUpdate> progress_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace soilcal::service
