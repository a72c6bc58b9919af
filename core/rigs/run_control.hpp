#pragma once
/// What a rig needs from its caller while it runs: a progress sink, a cancel flag and an
/// observer of the world. All are optional; a rig calls them between steps only (never from
/// inside the engine's loop).

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <random>
#include <string_view>

#include "core/world.hpp"

namespace soilcal::core {

/// One look at a running rig, e.g. for a VTK frame (core/vtk_writer.hpp).
struct Observation {
  std::string_view phase;  ///< as passed to RunControl::progress
  const World& world;      ///< read-only, between two steps
  std::size_t run = 0;     ///< which run of a series (run_shear_series: the normal stress's index)
  bool phase_end = false;  ///< the end of `phase` (else a periodic look)
};

/// Progress, cancellation and observation of one rig run (runnable from a worker thread).
struct RunControl {
  /// Called with the phase name ("filling", "settling", "lifting", "measuring",
  /// "consolidating", "shearing") and the overall fraction done in [0, 1].
  std::function<void(std::string_view phase, double fraction)> progress;
  /// Checked between steps; when it becomes true the rig stops and returns a cancelled result.
  const std::atomic<bool>* cancel = nullptr;
  /// Called at the end of each phase with the phase name and the world (read-only), e.g. to
  /// write a VTK snapshot (`observer` also sees periodic looks and the run of a series).
  std::function<void(std::string_view phase, const World& world)> snapshot;

  /// Called at the end of each phase and, if `observe_every_s` > 0, every that much simulated
  /// time (rounded to whole steps), with the world; the rig itself writes nothing.
  std::function<void(const Observation&)> observer;
  double observe_every_s = 0.0;
  /// Passed on as Observation::run (a series sets it for each of its runs).
  std::size_t run_index = 0;

  [[nodiscard]] bool cancelled() const { return cancel != nullptr && cancel->load(std::memory_order_relaxed); }
  void phase_done(std::string_view phase, const World& world) const {
    if (snapshot) snapshot(phase, world);
    if (observer) observer(Observation{phase, world, run_index, true});
  }
  /// A rig calls this after every step; it calls the observer every `observe_every_s`.
  void stepped(std::string_view phase, const World& world) const {
    if (!observer || !(observe_every_s > 0.0)) return;
    const auto every =
        std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(observe_every_s / world.time_step_s())));
    if (world.steps() % every == 0) observer(Observation{phase, world, run_index, false});
  }
  void report(std::string_view phase, double fraction) const {
    if (progress) progress(phase, fraction < 0.0 ? 0.0 : (fraction > 1.0 ? 1.0 : fraction));
  }
};

/// Uniform double in [0, 1) from the top 53 bits of one mt19937_64 draw: the same on every
/// platform (std::uniform_real_distribution is not specified across standard libraries).
inline double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace soilcal::core
