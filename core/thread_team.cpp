#include "core/thread_team.hpp"

#include <sched.h>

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
// The gate: a window of runs handed out and one of runs alone, each kGateWindow of run time; the
// faster way (handing out must be 3 % faster) is then kept for a hold, doubling up to
// kGateHoldMax while the verdict stays the same.
constexpr milliseconds kGateWindow{20}, kGateHoldFirst{200}, kGateHoldMax{3000};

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
  if (!gate_.hand_out(start)) {
    for (std::size_t k = 0; k < tasks; ++k) call(context, k);
    gate_.record(false, Clock::now() - start);
    return;
  }
  // all tasks of the last generation are done: nobody reads these until the ticket moves on
  tasks_.store(tasks, std::memory_order_relaxed);
  call_.store(call, std::memory_order_relaxed);
  context_.store(context, std::memory_order_relaxed);
  done_.store(0, std::memory_order_relaxed);
  caller_cpu_.store(sched_getcpu(), std::memory_order_relaxed);
  const std::uint32_t g = generation_.load(std::memory_order_relaxed) + 1;
  ticket_.store(static_cast<std::uint64_t>(g) << 32 | tasks, std::memory_order_release);
  generation_.store(g, std::memory_order_release);
  generation_.notify_all();  // a system call only if a worker sleeps (libstdc++ counts waiters)
  (void)work(g, false, false);
  const auto all = static_cast<std::uint32_t>(tasks);
  thread_local SpinPolicy policy;
  std::uint32_t d = done_.load(std::memory_order_acquire);
  while (d != all) d = wait_for_change(done_, d, policy);
  gate_.record(true, Clock::now() - start);
}

// Measured, not estimated: on this VM tasks run concurrently on two vCPUs can cost up to twice
// the CPU time they cost alone (docs/PERFORMANCE.md), so the workers' task time says nothing of
// what the caller saved; the run times of the two ways, over the same kind of windows, do.
bool ThreadTeam::Gate::hand_out(Clock::time_point now) {
  if (phase == Phase::hold && now >= phase_end) phase = Phase::try_open;
  if (phase == Phase::try_open && time[0] >= kGateWindow) phase = Phase::try_alone;
  if (phase == Phase::try_alone && time[1] >= kGateWindow) {
    const double open = std::chrono::duration<double>(time[0]).count() / static_cast<double>(runs[0]);
    const double alone = std::chrono::duration<double>(time[1]).count() / static_cast<double>(runs[1]);
    const bool verdict = open < 0.97 * alone;
    hold = verdict == held_open && hold > Clock::duration{} ? std::min<Clock::duration>(2 * hold, kGateHoldMax)
                                                            : Clock::duration{kGateHoldFirst};
    held_open = verdict;
    phase = Phase::hold;
    phase_end = now + hold;
    time[0] = time[1] = {};
    runs[0] = runs[1] = 0;
  }
  return phase == Phase::try_open || (phase == Phase::hold && held_open);
}

void ThreadTeam::Gate::record(bool handed_out, Clock::duration run_time) {
  if (phase == Phase::try_open && handed_out) {
    time[0] += run_time;
    ++runs[0];
  } else if (phase == Phase::try_alone && !handed_out) {
    time[1] += run_time;
    ++runs[1];
  }
}

bool ThreadTeam::work(std::uint32_t generation, bool from_back, bool worker) {
  std::uint64_t t = ticket_.load(std::memory_order_acquire);
  while (static_cast<std::uint32_t>(t >> 32) == generation) {
    const std::uint64_t front = (t >> 16) & 0xffffu, back = t & 0xffffu;
    if (front >= back) return true;
    // a worker on the caller's core would only take turns with it (and hold it up with the tasks
    // it claimed): leave them to the caller (sched_getcpu reads the vDSO, ~20 ns)
    if (worker && sched_getcpu() == caller_cpu_.load(std::memory_order_relaxed)) return false;
    const std::uint64_t claimed = from_back ? t - 1 : t + (std::uint64_t{1} << 16);
    if (!ticket_.compare_exchange_weak(t, claimed, std::memory_order_acq_rel, std::memory_order_acquire)) continue;
    call_.load(std::memory_order_relaxed)(context_.load(std::memory_order_relaxed), from_back ? back - 1 : front);
    if (done_.fetch_add(1, std::memory_order_acq_rel) + 1 == tasks_.load(std::memory_order_relaxed)) done_.notify_one();
    t = ticket_.load(std::memory_order_acquire);
  }
  return true;
}

void ThreadTeam::worker_loop(bool from_back) {
  std::uint32_t seen = 0;
  SpinPolicy policy;
  bool shared = false;  // the last generation found this worker on the caller's CPU
  for (;;) {
    if (shared) {  // do not spin on the caller's CPU: sleep until the next loop
      while (generation_.load(std::memory_order_acquire) == seen) generation_.wait(seen, std::memory_order_acquire);
      seen = generation_.load(std::memory_order_acquire);
    } else {
      seen = wait_for_change(generation_, seen, policy);
    }
    if (stop_.load(std::memory_order_relaxed)) return;
    shared = !work(seen, from_back, true);
  }
}

}  // namespace soilcal::core
