#pragma once
/// The *settle* benchmark of issue 3: spheres on a simple cubic lattice fall into an open box
/// (floor and four side walls) and settle. Run identically by soilcal, LIGGGHTS and LAMMPS
/// (bench/), so that wall time per particle-step compares the engines like for like.
///
/// Default problem (29,791 spheres): box x, y in [-0.05, 0.05] m, floor z = 0; spheres of
/// diameter 3 mm, density 2650 kg/m^3, on a 31^3 lattice of spacing 3.2 mm filling x, y in
/// [-0.048, 0.048], z in [0.0016, 0.0976]; E = 8.4e6 Pa, nu = 0.4, e = 0.2, mu_s = 0.6, constant-
/// torque rolling mu_r = 0.15 (EDEM type A); g = 9.81; dt = 1e-5 s; 20,000 steps; optional JKR
/// gamma = 0.33 J/m^2. Other particle counts use an n^3 lattice (n = round(cbrt(N))) of the same
/// spacing and a box 2 mm wider than the lattice on each side.

#include <cstdint>
#include <string>
#include <vector>

#include "core/vec3.hpp"

namespace soilcal::core {

struct SettleOptions {
  std::uint64_t particles = 29791;  ///< rounded to the nearest cube n^3
  std::uint64_t steps = 20000;
  bool jkr = false;        ///< add JKR cohesion, gamma = 0.33 J/m^2
  bool dense = false;      ///< jitter the lattice (seeded) so it collapses into a random packing
  int threads = 1;         ///< engine threads (results are bitwise reproducible per count)
  std::uint64_t seed = 1;  ///< for `dense`
  double skin_m = 0.6e-3;  ///< Verlet skin (LIGGGHTS' 0.6 mm)
  /// Type A's mu_r. On the jittered lattice it decides the end state: 0.15 holds the columns
  /// (type A's at-rest limit, rolling_constant_torque.hpp), 0 lets them collapse.
  double rolling_friction = 0.15;
};

struct SettleResult {
  std::uint64_t particles = 0;
  std::uint64_t steps = 0;  ///< steps actually run
  double wall_s = 0.0;      ///< wall-clock time of the time loop (set-up excluded)
  double cpu_s = 0.0;       ///< process CPU time of the time loop (all threads)
  double particle_steps_per_s = 0.0;
  std::uint64_t contacts = 0;       ///< pair + wall contacts at the last step
  std::uint64_t pair_contacts = 0;  ///< sphere-sphere contacts (28,830 = 961 columns x 30 for 31^3)
  std::uint64_t wall_contacts = 0;  ///< sphere-wall contacts (961 on the floor)
  std::uint64_t neighbor_rebuilds = 0;
  /// pair and wall contacts per particle-step, averaged over the steps run (the settle starts
  /// with none and ends with ~1 per sphere: its mean is what its cost per particle-step reflects)
  double mean_pair_contacts_per_particle = 0.0;
  double mean_wall_contacts_per_particle = 0.0;
  /// every sphere's coordinates summed in id order: a digest of the end state, for tests that
  /// compare two ways of computing one trajectory bit for bit
  double position_sum_m = 0.0;
  bool ok = true;     ///< false if the run diverged
  std::string error;  ///< the divergence message when !ok
};

/// The problem's geometry: the spheres' centres (lattice order, jittered when `dense`), their
/// radius and the box's half width. One copy, used by run_settle and by the bench that writes
/// the same packing for LIGGGHTS (bench/settle_main.cpp --write-data).
struct SettleGeometry {
  std::vector<Vec3> centres_m;
  double radius_m = 1.5e-3;
  double half_box_m = 0.0;
};
SettleGeometry settle_geometry(const SettleOptions& options);

/// Builds and runs the settle problem. Throws std::invalid_argument for bad options.
SettleResult run_settle(const SettleOptions& options);

}  // namespace soilcal::core
