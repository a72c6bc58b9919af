#pragma once
/// The rig-shaped engine benchmark of issue 15: one angle-of-repose run (aor_rig.hpp) timed per
/// phase (filling, lifting, settling), with the engine's work per phase (steps, contacts,
/// neighbour rebuilds). `soilcal bench aor` and bench/soilcal_bench_rig print it.

#include <array>
#include <cstdint>

#include "core/rigs/aor_rig.hpp"

namespace soilcal::core {

/// Cost of one phase of the run (its end is the rig's `phase_done` callback).
struct AorPhaseCost {
  const char* name = "";
  std::uint64_t steps = 0;
  double cpu_s = 0.0;  ///< process CPU time (all threads)
  double wall_s = 0.0;
  std::uint64_t neighbor_rebuilds = 0;
  double contacts_per_particle = 0.0;       ///< pair + wall contacts per sphere at the phase's end
  double wall_contacts_per_particle = 0.0;  ///< of which with walls
  /// pair and wall contacts per particle-step, averaged over the phase's steps
  double mean_pair_contacts_per_particle = 0.0;
  double mean_wall_contacts_per_particle = 0.0;
  /// CPU ns per particle-step (sphere-steps, clump members counted as spheres).
  [[nodiscard]] double ns_per_particle_step(std::size_t spheres) const {
    return steps == 0 || spheres == 0 ? 0.0 : 1e9 * cpu_s / (static_cast<double>(steps) * static_cast<double>(spheres));
  }
};

struct AorBenchResult {
  AorResult run;       ///< the rig's own result (angle, steps, ...)
  double cpu_s = 0.0;  ///< whole run incl. set-up and measurement
  double wall_s = 0.0;
  std::array<AorPhaseCost, 3> phases;  ///< filling, lifting, settling
};

/// Runs `run_aor(spec, params, seed)` and times its phases. Throws what run_aor throws.
AorBenchResult run_aor_bench(const AorSpec& spec, const SoilParameters& params, std::uint64_t seed);

/// Process CPU time in seconds (all threads).
double process_cpu_s();

}  // namespace soilcal::core
