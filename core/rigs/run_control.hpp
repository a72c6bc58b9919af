#pragma once
/// What a rig needs from its caller while it runs: a progress sink and a cancel flag. Both are
/// optional; a rig calls them between steps only (never from inside the engine's loop).

#include <atomic>
#include <cstdint>
#include <functional>
#include <random>
#include <string_view>

namespace soilcal::core {

class World;

/// Progress and cancellation of one rig run (runnable from a worker thread).
struct RunControl {
  /// Called with the phase name ("filling", "settling", "lifting", "measuring",
  /// "consolidating", "shearing") and the overall fraction done in [0, 1].
  std::function<void(std::string_view phase, double fraction)> progress;
  /// Checked between steps; when it becomes true the rig stops and returns a cancelled result.
  const std::atomic<bool>* cancel = nullptr;
  /// Called at the end of each phase with the phase name and the world (read-only), e.g. to
  /// write a VTK snapshot; the rig itself writes nothing.
  std::function<void(std::string_view phase, const World& world)> snapshot;

  [[nodiscard]] bool cancelled() const { return cancel != nullptr && cancel->load(std::memory_order_relaxed); }
  void phase_done(std::string_view phase, const World& world) const {
    if (snapshot) snapshot(phase, world);
  }
  void report(std::string_view phase, double fraction) const {
    if (progress) progress(phase, fraction < 0.0 ? 0.0 : (fraction > 1.0 ? 1.0 : fraction));
  }
};

/// Uniform double in [0, 1) from the top 53 bits of one mt19937_64 draw: the same on every
/// platform (std::uniform_real_distribution is not specified across standard libraries).
inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

}  // namespace soilcal::core
