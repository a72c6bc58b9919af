#include "core/thread_team.hpp"

#include <algorithm>
#include <stdexcept>

namespace soilcal::core {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::microseconds;
using std::chrono::milliseconds;

// Spin through gaps up to this long: the serial parts between the loops of a step (walls, a
// rebuild of a small scene) are shorter; a longer gap (a rebuild of 30,000 spheres, the rig's own
// work between steps) is then slept through.
constexpr microseconds kSpinBudget{500};
// A spinning thread that sees the clock jump by this much was descheduled meanwhile.
constexpr microseconds kPreempted{40};
// Every kJudge of spinning: if more than 40 % of it was lost to other work on the core (a core
// shared with another busy thread loses half; a scheduler tick for a background job loses a few
// ms), sleep instead of spinning for a back-off, doubling (up to kBackoffMax) while that keeps
// happening.
constexpr milliseconds kJudge{20}, kBackoffFirst{20}, kBackoffMax{1000};
// The gate: runs are judged over windows this long; when handing out lost time in a window, the
// caller runs alone for a back-off (doubling up to kGateBackoffMax while handing out loses).
constexpr milliseconds kGateWindow{10}, kGateBackoffFirst{50}, kGateBackoffMax{2000};

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// Per waiting thread: whether spinning is worth it now.
class SpinPolicy {
 public:
  [[nodiscard]] bool spin_at(Clock::time_point now) const { return now >= no_spin_until_; }
  void account(Clock::duration spun, Clock::duration lost, Clock::time_point now) {
    spun_ += spun;
    lost_ += lost;
    if (spun_ + lost_ < kJudge) return;
    if (5 * lost_ > 2 * (spun_ + lost_)) {
      no_spin_until_ = now + backoff_;
      backoff_ = std::min<Clock::duration>(2 * backoff_, kBackoffMax);
    } else {
      backoff_ = kBackoffFirst;
    }
    spun_ = lost_ = {};
  }

 private:
  Clock::time_point no_spin_until_{};
  Clock::duration backoff_ = kBackoffFirst, spun_{}, lost_{};
};

// Spins until `a` no longer holds `old`, at most kSpinBudget; returns the new value, or `old`.
template <class T>
T spin_for_change(const std::atomic<T>& a, T old, SpinPolicy& policy) {
  const Clock::time_point start = Clock::now();
  Clock::time_point last = start;
  Clock::duration lost{};
  T v = old;
  while (v == old && last - start < kSpinBudget) {
    for (int k = 0; k < 32 && v == old; ++k) {  // ~1 us between clock reads
      cpu_relax();
      v = a.load(std::memory_order_acquire);
    }
    const Clock::time_point now = Clock::now();
    if (now - last > kPreempted) lost += now - last;
    last = now;
  }
  policy.account(last - start - lost, lost, last);
  return v;
}

// Waits until `a` no longer holds `old`: spins while that pays (SpinPolicy), then sleeps in the
// kernel.
template <class T>
T wait_for_change(const std::atomic<T>& a, T old, SpinPolicy& policy) {
  T v = a.load(std::memory_order_acquire);
  if (v == old && policy.spin_at(Clock::now())) v = spin_for_change(a, old, policy);
  while (v == old) {
    a.wait(old, std::memory_order_acquire);
    v = a.load(std::memory_order_acquire);
  }
  return v;
}

}  // namespace

ThreadTeam::ThreadTeam(int threads) {
  for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { worker_loop(t == 1); });
}

ThreadTeam::~ThreadTeam() {
  stop_.store(true, std::memory_order_relaxed);
  generation_.fetch_add(1, std::memory_order_release);
  generation_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void ThreadTeam::run_erased(std::size_t tasks, Call call, void* context) {
  if (tasks > kMaxTasks) throw std::length_error("ThreadTeam::run: more than 65,535 tasks");
  const Clock::time_point start = Clock::now();
  if (start < gate_.closed_until) {
    for (std::size_t k = 0; k < tasks; ++k) call(context, k);
    return;
  }
  // all tasks of the last generation are done: nobody reads these until the ticket moves on
  tasks_.store(tasks, std::memory_order_relaxed);
  call_.store(call, std::memory_order_relaxed);
  context_.store(context, std::memory_order_relaxed);
  done_.store(0, std::memory_order_relaxed);
  worker_busy_ns_.store(0, std::memory_order_relaxed);
  const std::uint32_t g = generation_.load(std::memory_order_relaxed) + 1;
  ticket_.store(static_cast<std::uint64_t>(g) << 32 | tasks, std::memory_order_release);
  generation_.store(g, std::memory_order_release);
  generation_.notify_all();  // a system call only if a worker sleeps (libstdc++ counts waiters)
  work(g, false, false);
  const Clock::time_point mine_done = Clock::now();
  const auto all = static_cast<std::uint32_t>(tasks);
  thread_local SpinPolicy policy;
  std::uint32_t d = done_.load(std::memory_order_acquire);
  while (d != all) d = wait_for_change(done_, d, policy);
  const Clock::duration worker_busy{worker_busy_ns_.load(std::memory_order_relaxed)};
  gate_.record(start, mine_done, Clock::now(), std::chrono::duration_cast<Clock::duration>(worker_busy));
}

// Saved: the time the workers spent in tasks (the caller would have spent it); stalled: the
// caller's wait for the workers' last tasks. A worker that loses its core inside a task adds the
// lost time to both, so the window then shows no gain.
void ThreadTeam::Gate::record(Clock::time_point start, Clock::time_point mine_done, Clock::time_point all_done,
                              Clock::duration worker_busy) {
  saved += worker_busy;
  stalled += all_done - mine_done;
  window += all_done - start;
  if (window < kGateWindow) return;
  if (backoff == Clock::duration{}) backoff = kGateBackoffFirst;
  if (stalled > saved) {
    closed_until = all_done + backoff;
    backoff = std::min<Clock::duration>(2 * backoff, kGateBackoffMax);
  } else {
    backoff = kGateBackoffFirst;
  }
  window = saved = stalled = {};
}

void ThreadTeam::work(std::uint32_t generation, bool from_back, bool timed) {
  std::uint64_t t = ticket_.load(std::memory_order_acquire);
  while (static_cast<std::uint32_t>(t >> 32) == generation) {
    const std::uint64_t front = (t >> 16) & 0xffffu, back = t & 0xffffu;
    if (front >= back) return;
    const std::uint64_t claimed = from_back ? t - 1 : t + (std::uint64_t{1} << 16);
    if (!ticket_.compare_exchange_weak(t, claimed, std::memory_order_acq_rel, std::memory_order_acquire)) continue;
    const Clock::time_point t0 = timed ? Clock::now() : Clock::time_point{};
    call_.load(std::memory_order_relaxed)(context_.load(std::memory_order_relaxed), from_back ? back - 1 : front);
    if (timed) worker_busy_ns_.fetch_add((Clock::now() - t0).count(), std::memory_order_relaxed);
    if (done_.fetch_add(1, std::memory_order_acq_rel) + 1 == tasks_.load(std::memory_order_relaxed)) done_.notify_one();
    t = ticket_.load(std::memory_order_acquire);
  }
}

void ThreadTeam::worker_loop(bool from_back) {
  std::uint32_t seen = 0;
  SpinPolicy policy;
  for (;;) {
    seen = wait_for_change(generation_, seen, policy);
    if (stop_.load(std::memory_order_relaxed)) return;
    work(seen, from_back, true);
  }
}

}  // namespace soilcal::core
