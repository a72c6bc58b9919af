#pragma once
/// The engine's own threads (issue 15): persistent workers that run the tasks of one parallel
/// loop, handed out one at a time through an atomic counter, the calling thread taking part.
/// A waiting thread spins for a few microseconds (the gap between the loops of one step) and then
/// sleeps in the kernel (std::atomic::wait, a futex on Linux). libgomp's default instead spins
/// ~300,000 iterations at every barrier, so a thread whose partner waited for a core burnt the
/// core that partner needed: two threads ran 2-30x slower than one on a loaded machine unless
/// OMP_WAIT_POLICY=passive was set before the program started (docs/PERFORMANCE.md).
///
/// The caller never waits for a worker that has not woken up: it runs every task no worker has
/// claimed, so on a loaded machine the team degrades to one thread instead of waiting for a core.
/// Which thread runs a task is not fixed; results that must not depend on it are per task
/// (the World's chunks and their halo buffers) and combined in task order by the caller.

#include <atomic>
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

  /// Runs task(k) for every k in [0, tasks) on the team and returns when all have run. `task`
  /// must not throw. One run() at a time per team.
  template <class F>
  void run(std::size_t tasks, F&& task) {
    run_erased(
        tasks, [](void* f, std::size_t k) { (*static_cast<std::remove_reference_t<F>*>(f))(k); }, &task);
  }

 private:
  using Call = void (*)(void*, std::size_t);
  void run_erased(std::size_t tasks, Call call, void* context);
  void work(std::uint32_t generation);  // claims and runs this generation's tasks until none is left
  void worker_loop();

  std::vector<std::thread> workers_;
  // A task is claimed by advancing ticket_ = generation << 32 | next task index, so a thread that
  // wakes late claims nothing of a finished generation, and run() waits only for claimed tasks:
  // never for a worker that has not woken up.
  std::atomic<std::uint64_t> ticket_{0};
  std::atomic<std::uint32_t> generation_{0};  // what sleeping workers wait on
  std::atomic<std::uint32_t> done_{0};        // tasks of this generation finished
  std::atomic<std::size_t> tasks_{0};
  std::atomic<Call> call_{nullptr};
  std::atomic<void*> context_{nullptr};
  std::atomic<bool> stop_{false};
};

}  // namespace soilcal::core
