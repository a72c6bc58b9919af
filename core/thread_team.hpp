#pragma once
/// The engine's own threads (issue 15): persistent workers that run the tasks of one parallel
/// loop, handed out one at a time through an atomic counter, the calling thread taking part.
///
/// Waiting (docs/PERFORMANCE.md, "Two threads that help"): a futex wake-up costs 30-300 us on this
/// VM, longer than the gap between the loops of a step (a few us to a few hundred), so a worker
/// that slept between loops arrived after the caller had run every task. A worker therefore spins
/// through the gaps, up to kSpinBudget, and then sleeps in the kernel (std::atomic::wait). While
/// spinning it watches the clock: when it loses much of its spinning to other work on its core it
/// stops spinning for a back-off (doubling up to a second), so that on a loaded core it neither
/// burns the time the other process needs nor gets preempted in the middle of a task it claimed;
/// a worker that finds itself on the caller's CPU claims nothing (it would only take turns with the
/// caller). libgomp's default spun ~300,000 iterations at every barrier whatever the load: two
/// threads ran 2-30x slower than one on a loaded machine.
///
/// The caller never waits for a worker that has not woken up: it runs every task no worker has
/// claimed. It does wait for a task a worker claimed and then lost its core in the middle of, and
/// on this VM tasks run on both vCPUs at once can cost up to twice their CPU time alone; so run()
/// also times windows of runs handed out against windows of runs alone and keeps the faster way
/// for a while (Gate). Which thread runs a task is not fixed; results that must not depend on it
/// are per task (the World's chunks, one colour at a time) and combined in task order by the caller.

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <thread>
#include <type_traits>
#include <vector>

namespace soilcal::core {

class ThreadTeam {
 public:
  /// A team of `threads` (>= 1): threads - 1 workers plus the caller of run().
  explicit ThreadTeam(int threads);
  ~ThreadTeam();
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;

  [[nodiscard]] int size() const { return static_cast<int>(workers_.size()) + 1; }

  static constexpr std::size_t kMaxTasks = 0xffff;

  /// Runs task(k) for every k in [0, tasks) on the team and returns when all have run; tasks <=
  /// kMaxTasks (else std::length_error). `task` must not throw. One run() at a time per team.
  /// The caller takes tasks from the front, the first worker from the back: with two threads each
  /// keeps about the same half of every loop from step to step, and with it that half's particles
  /// in its core's caches.
  template <class F>
  void run(std::size_t tasks, F&& task) {
    run_erased(
        tasks, [](void* f, std::size_t k) { (*static_cast<std::remove_reference_t<F>*>(f))(k); }, &task);
  }

 private:
  using Call = void (*)(void*, std::size_t);
  using Clock = std::chrono::steady_clock;
  // Whether handing tasks out pays: the caller times a window of runs handed out against one of
  // runs alone, then keeps the faster way for a hold (thread_team.cpp).
  struct Gate {
    enum class Phase { try_open, try_alone, hold };
    Phase phase = Phase::try_open;
    bool held_open = true;
    Clock::time_point phase_end{};
    Clock::duration hold{}, time[2]{};  // time[0]: runs handed out, time[1]: runs alone
    std::size_t runs[2]{};
    bool hand_out(Clock::time_point now);
    void record(bool handed_out, Clock::duration run_time);
  };
  void run_erased(std::size_t tasks, Call call, void* context);
  // Claims and runs this generation's tasks until none is left, from the front or the back;
  // `worker`: stops claiming while on the caller's CPU (then returns false).
  bool work(std::uint32_t generation, bool from_back, bool worker);
  void worker_loop(bool from_back);

  std::vector<std::thread> workers_;
  // A task is claimed by moving one end of ticket_ = generation << 32 | front << 16 | back (the
  // tasks not yet claimed are [front, back)), so a thread that wakes late claims nothing of a
  // finished generation, and run() waits only for claimed tasks: never for a worker that has not
  // woken up. Each counter has its own cache line: the workers
  // spin on generation_ while the claims and completions write the other two.
  alignas(64) std::atomic<std::uint64_t> ticket_{0};
  alignas(64) std::atomic<std::uint32_t> generation_{0};  // what waiting workers watch
  std::atomic<std::size_t> tasks_{0};
  std::atomic<Call> call_{nullptr};
  std::atomic<void*> context_{nullptr};
  std::atomic<bool> stop_{false};
  std::atomic<int> caller_cpu_{-1};                 // where the caller of run() is
  alignas(64) std::atomic<std::uint32_t> done_{0};  // tasks of this generation finished
  Gate gate_;                                       // the caller's only
};

}  // namespace soilcal::core
