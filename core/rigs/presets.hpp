#pragma once
/// Rig presets: `paper` (the paper's geometry and particle size) and `quick` (the same geometry
/// with coarse particles, for CI and demos).
///
/// Paper particle radius, from Liu et al. 2023, Eq. 14 solved for R:
///   R = T_r (0.1631 nu + 0.8766) / (pi sqrt(rho / G)).
/// The AoR calibration reports T_r = 1.5e-4 s (Sec. 2.6) with G varied over the PB range
/// 1e6..5e6 Pa; at its centre G = 3e6 Pa, nu = 0.4, rho = 2650 kg/m^3 this gives R = 1.51 mm.
/// The corrected DS model reports T_r = 4.76e-5 s with G = 3e7 Pa (Sec. 3.5), which gives
/// R = 1.52 mm: both steps describe the same particles, R = 1.5 mm. (Using Table 6's G = 3e7 Pa
/// with the AoR step would give R = 4.8 mm, inconsistent with the DS step.)
///
/// Quick preset: particles of mean radius 4 mm in the same 80 x 250 mm cylinder and fill, about
/// 1,100 spheres. Cohesion against weight is the Bond number Bo = F_pull-off / (m g); JKR
/// pull-off is 3 pi gamma R* (R* = R/2 for equal spheres) and m g ~ rho g R^3, so
/// Bo ~ gamma / (rho g R^2). To keep the paper preset's Bo the quick preset multiplies the
/// surface energies by (R_quick / R_paper)^2 = (4 / 1.5)^2 = 7.1 (AorSpec::surface_energy_scale);
/// parameter sets stay in the paper's units (the PB range 0.1..1 J/m^2 of factor I).
/// What this scaling does not keep: the JKR work of separation, ~ gamma^(5/3) R^(4/3) / E*^(2/3),
/// against the kinetic energy of a particle, ~ rho g R^4, grows as R^(2/3) under gamma ~ R^2
/// (1.9x for the quick preset), so coarse particles stick more in collisions. Measured (seed 1):
/// Table 6 parameters - paper preset 29.8 deg (20,598 spheres), quick 46.8 / 50.8 deg (seeds 1,
/// 2); PB centre - paper 45.2 deg, quick 49.8 / 48.1 / 52.9. The quick preset is for CI and
/// demos (trends, plumbing), not for calibrating numbers.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "core/rigs/aor_rig.hpp"
#include "core/rigs/shear_rig.hpp"

namespace soilcal::core {

enum class Preset { quick, paper };

/// "quick" or "paper"; throws std::invalid_argument naming the allowed values otherwise.
Preset preset_from_name(std::string_view name);
std::string_view preset_name(Preset p);

/// Paper Eq. 14 solved for the radius: R = T_r (0.1631 nu + 0.8766) / (pi sqrt(rho / G)).
double radius_from_rayleigh_step_m(double rayleigh_step_s, double density_kg_m3, double shear_modulus_Pa,
                                   double poisson_ratio);

/// The paper's particle radius (1.5 mm, see above).
inline constexpr double paper_particle_radius_m = 1.5e-3;
/// Mean particle radius of the quick preset.
inline constexpr double quick_particle_radius_m = 4.0e-3;
/// Single-core throughput used for run-time estimates: particle-steps per CPU second of the AoR
/// rig (JKR + EPSD, the faceted tube), measured on the development machine (GCC 12 -O3
/// -march=native): 1.0-1.2e7.
inline constexpr double estimated_particle_steps_per_s = 1.1e7;

/// The AoR rig of a preset. `shapes` is the particle shape mix (soil_shapes.hpp): both presets
/// default to spheres (the calibrated numbers above are for spheres); pass
/// `shape_mix_from_name("mix")` for the paper's three agglomerate shapes (Sec. 2.4, Fig. 4).
/// The mix keeps the size distribution as equivalent-volume radii, so particle count and mass
/// stay those of the sphere preset; the step follows the smallest clump sphere (cones: ~2.7x
/// the steps).
AorSpec aor_preset(Preset p, const ShapeMix& shapes = ShapeMix::spheres());

/// Named shape mixes: "spheres" (default), "mix" (sphere / ellipsoid / cone a third each by
/// number, ShapeMix::equal_thirds), "ellipsoids", "cones" (one shape only). Throws
/// std::invalid_argument naming the allowed values otherwise.
ShapeMix shape_mix_from_name(std::string_view name);

/// Mean particle radius of the quick direct-shear preset: the 20 mm specimen stays 5 diameters
/// high (4 mm spheres would leave 2.5).
inline constexpr double quick_shear_particle_radius_m = 2.0e-3;

/// The direct shear rig of a preset: 61.8 mm x 20 mm cylindrical box; quick: 2 mm spheres
/// (~950), surface energy x (2/1.5)^2; paper: 1.5 mm spheres (~2,300). Shear speed 0.02 m/s
/// (10x the physical 0.002 m/s), inertial number < 1e-3 from 50 kPa up.
ShearSpec shear_preset(Preset p);

/// What a preset will cost with these parameters (printed by the service before a run).
struct PresetReport {
  std::string preset;
  std::size_t particles = 0;  ///< from the rain target
  double mean_radius_m = 0.0;
  double time_step_s = 0.0;           ///< time_step_fraction x Rayleigh step of the smallest particle
  double rayleigh_time_step_s = 0.0;  ///< Liu et al. 2023, Eq. 14
  double sim_time_estimate_s = 0.0;   ///< filling + lifting + settling, typical
  std::uint64_t steps_estimate = 0;
  double expected_wall_s = 0.0;       ///< steps x particles / throughput / threads
  double surface_energy_scale = 1.0;  ///< Bond-number scaling applied to gamma
  std::string notes;                  ///< one-line summary for humans
};

/// Estimates particle count, time step and run time of an AoR spec (no simulation).
PresetReport describe_aor(const AorSpec& spec, const SoilParameters& params);
/// The same for one direct shear test at `normal_stress_Pa` (the step depends on the stress).
PresetReport describe_shear(const ShearSpec& spec, const SoilParameters& params, double normal_stress_Pa);

}  // namespace soilcal::core
