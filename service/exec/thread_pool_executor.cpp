#include "service/exec/thread_pool_executor.hpp"

#include <chrono>

namespace soilcal::service {

ThreadPoolExecutor::ThreadPoolExecutor(int workers, Runner runner) : runner_(std::move(runner)) {
  if (workers <= 0) workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  for (int i = 0; i < workers; ++i) threads_.emplace_back([this] { work(); });
}

ThreadPoolExecutor::~ThreadPoolExecutor() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    for (auto& [id, flag] : cancel_flags_) *flag = true;
  }
  wake_.notify_all();
  for (auto& t : threads_) t.join();
}

int ThreadPoolExecutor::free_slots() const {
  std::lock_guard lock(mutex_);
  return std::max(0, static_cast<int>(threads_.size()) - static_cast<int>(cancel_flags_.size()));
}

int ThreadPoolExecutor::in_flight() const {
  std::lock_guard lock(mutex_);
  return static_cast<int>(cancel_flags_.size());
}

void ThreadPoolExecutor::submit(PointJob job) {
  {
    std::lock_guard lock(mutex_);
    cancel_flags_[job.run_id] = std::make_shared<std::atomic<bool>>(false);
    queue_.push_back(std::move(job));
  }
  wake_.notify_one();
}

std::vector<PointResult> ThreadPoolExecutor::take_results() {
  std::lock_guard lock(mutex_);
  std::vector<PointResult> out;
  out.swap(results_);
  for (const auto& r : out) cancel_flags_.erase(r.run_id);
  return out;
}

std::vector<ProgressUpdate> ThreadPoolExecutor::take_progress() {
  std::lock_guard lock(mutex_);
  std::vector<ProgressUpdate> out;
  for (auto& [id, p] : progress_) out.push_back(p);
  progress_.clear();
  return out;
}

void ThreadPoolExecutor::cancel(std::int64_t run_id) {
  std::lock_guard lock(mutex_);
  if (auto it = cancel_flags_.find(run_id); it != cancel_flags_.end()) *it->second = true;
}

void ThreadPoolExecutor::work() {
  for (;;) {
    PointJob job;
    std::shared_ptr<std::atomic<bool>> cancel;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      job = std::move(queue_.front());
      queue_.pop_front();
      cancel = cancel_flags_.at(job.run_id);
    }
    // The time limit is enforced through the same flag the rig polls between steps.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(job.time_limit_s);
    bool timed_out = false;
    const ProgressSink sink = [&](double fraction, const std::string& phase) {
      if (std::chrono::steady_clock::now() > deadline && !*cancel) {
        timed_out = true;
        *cancel = true;
      }
      std::lock_guard lock(mutex_);
      progress_[job.run_id] = {job.run_id, fraction, phase};
    };
    // The outermost guard of a worker: a runner that throws fails its run, never the thread.
    PointResult r;
    try {
      r = runner_(job, sink, *cancel);
    } catch (const std::exception& e) {
      r.ok = false;
      r.error = std::string("simulation error: ") + e.what();
    } catch (...) {
      r.ok = false;
      r.error = "simulation error: unknown exception";
    }
    r.run_id = job.run_id;
    if (timed_out && !r.ok) r.error = "time limit of " + std::to_string(job.time_limit_s) + " s exceeded";
    std::lock_guard lock(mutex_);
    results_.push_back(std::move(r));
  }
}

}  // namespace soilcal::service
