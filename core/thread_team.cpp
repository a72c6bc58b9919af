#include "core/thread_team.hpp"

namespace soilcal::core {
namespace {

// ~10-30 us of spinning (PAUSE is ~40-140 cycles on current x86): longer than the serial part
// between the two parallel loops of a step on the rigs, far shorter than a scheduler time slice.
constexpr int kSpins = 4096;

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// Waits until `a` no longer holds `old`: spins, then sleeps in the kernel.
template <class T>
T wait_for_change(const std::atomic<T>& a, T old) {
  for (int k = 0; k < kSpins; ++k) {
    const T v = a.load(std::memory_order_acquire);
    if (v != old) return v;
    cpu_relax();
  }
  T v = a.load(std::memory_order_acquire);
  while (v == old) {
    a.wait(old, std::memory_order_acquire);
    v = a.load(std::memory_order_acquire);
  }
  return v;
}

}  // namespace

ThreadTeam::ThreadTeam(int threads) {
  for (int t = 1; t < threads; ++t) workers_.emplace_back([this] { worker_loop(); });
}

ThreadTeam::~ThreadTeam() {
  stop_.store(true, std::memory_order_relaxed);
  generation_.fetch_add(1, std::memory_order_release);
  generation_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void ThreadTeam::run_erased(std::size_t tasks, Call call, void* context) {
  // all tasks of the last generation are done: nobody reads these until the ticket moves on
  tasks_.store(tasks, std::memory_order_relaxed);
  call_.store(call, std::memory_order_relaxed);
  context_.store(context, std::memory_order_relaxed);
  done_.store(0, std::memory_order_relaxed);
  const std::uint32_t g = generation_.load(std::memory_order_relaxed) + 1;
  ticket_.store(static_cast<std::uint64_t>(g) << 32, std::memory_order_release);
  generation_.store(g, std::memory_order_release);
  generation_.notify_all();
  work(g);
  const auto all = static_cast<std::uint32_t>(tasks);
  std::uint32_t d = done_.load(std::memory_order_acquire);
  while (d != all) d = wait_for_change(done_, d);
}

void ThreadTeam::work(std::uint32_t generation) {
  std::uint64_t t = ticket_.load(std::memory_order_acquire);
  while (static_cast<std::uint32_t>(t >> 32) == generation) {
    const std::size_t k = t & 0xffffffffu, tasks = tasks_.load(std::memory_order_relaxed);
    if (k >= tasks) return;
    if (!ticket_.compare_exchange_weak(t, t + 1, std::memory_order_acq_rel, std::memory_order_acquire)) continue;
    call_.load(std::memory_order_relaxed)(context_.load(std::memory_order_relaxed), k);
    if (done_.fetch_add(1, std::memory_order_acq_rel) + 1 == tasks) done_.notify_one();
    t = ticket_.load(std::memory_order_acquire);
  }
}

void ThreadTeam::worker_loop() {
  std::uint32_t seen = 0;
  for (;;) {
    seen = wait_for_change(generation_, seen);
    if (stop_.load(std::memory_order_relaxed)) return;
    work(seen);
  }
}

}  // namespace soilcal::core
