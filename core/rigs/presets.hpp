#pragma once
/// Rig presets: `standard` (the campaign default), `quick` (a smoke test for CI and demos) and
/// `paper` (the paper's geometry and particle size). All three are one coarse graining
/// (CoarseGraining, aor_spec_at) at three particle radii in the paper's 80 x 250 mm tube.
///
/// Paper particle radius, from Liu et al. 2023, Eq. 14 solved for R:
///   R = T_r (0.1631 nu + 0.8766) / (pi sqrt(rho / G)).
/// The AoR calibration reports T_r = 1.5e-4 s (Sec. 2.6) with G varied over the PB range
/// 1e6..5e6 Pa; at its centre G = 3e6 Pa, nu = 0.4, rho = 2650 kg/m^3 this gives R = 1.51 mm.
/// The corrected DS model reports T_r = 4.76e-5 s with G = 3e7 Pa (Sec. 3.5), which gives
/// R = 1.52 mm: both steps describe the same particles, R = 1.5 mm. (Using Table 6's G = 3e7 Pa
/// with the AoR step would give R = 4.8 mm, inconsistent with the DS step.)
///
/// Coarse graining (docs/RESOLUTION.md, bench/aor_resolution.sh): particles of radius R in the
/// same tube, surface energies x (R / 1.5 mm)^K. The JKR pull-off force is 3 pi gamma R*, so
/// K = 1 keeps the adhesive force ~ d^2 and with it the bulk cohesive stress (Thakur et al.,
/// Powder Technol. 2016); K = 2 keeps each particle's Bond number (pull-off / weight) but raises
/// the bulk cohesive stress by R / 1.5 mm. Measured against the 1.5 mm heaps (`envelope`, EPSD
/// rolling, aor_resolution_bias) at the 13 points of Liu et al.'s screening design (Table 2) and
/// at Table 6 with three surface energies: at 3 mm, K = 1 reads +0.1 deg on average over the PB
/// points (RMS 2.1, no standing column), K = 1.5 +4.2 (RMS 6.0, columns standing where the
/// cohesion is strong and the friction low), K = 1.25 in between; K = 1 is 5.3 deg low at
/// gamma = 1 J/m^2 with Table 6's frictions, the one point where K = 1.5 did better. At weak
/// cohesion every K reads 2-4 deg high (the particle size itself). So the standard preset is
/// K = 1 at 3 mm, its response the `envelope` estimator (the lowest seed sd of the six, unbiased
/// on synthetic cones). quick keeps K = 2 and the sector angles (+17 deg over the PB points, 16
/// of 52 columns standing): it is the smoke test the CI tests were written against, not a
/// calibration.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "core/rigs/aor_rig.hpp"
#include "core/rigs/shear_rig.hpp"
#include "core/rigs/tillage_rig.hpp"

namespace soilcal::core {

/// quick: a smoke test for CI and demos, not a calibration (seed sd of the AoR 2-7 deg);
/// standard: the campaign default, the coarsest radius the resolution study (docs/RESOLUTION.md)
/// found faithful to the paper's particles and precise enough to calibrate; paper: the paper's
/// 1.5 mm particles (~2.5 h for a campaign on 2 cores).
enum class Preset { quick, standard, paper };

/// "quick", "standard" or "paper"; throws std::invalid_argument naming the allowed values otherwise.
Preset preset_from_name(std::string_view name);
std::string_view preset_name(Preset p);

/// Paper Eq. 14 solved for the radius: R = T_r (0.1631 nu + 0.8766) / (pi sqrt(rho / G)).
double radius_from_rayleigh_step_m(double rayleigh_step_s, double density_kg_m3, double shear_modulus_Pa,
                                   double poisson_ratio);

/// The paper's particle radius (1.5 mm, see above).
inline constexpr double paper_particle_radius_m = 1.5e-3;
/// Mean particle radius of the quick preset.
inline constexpr double quick_particle_radius_m = 4.0e-3;
/// Mean particle radius of the standard preset (docs/RESOLUTION.md).
inline constexpr double standard_particle_radius_m = 3.0e-3;

/// How a preset coarse-grains the paper's particles: the AoR rig keeps its size (80 x 250 mm
/// tube) and the particles grow to `radius_m`; surface energies are multiplied by
/// (radius_m / paper radius)^gamma_exponent. K = 2 keeps each particle's Bond number; K = 1
/// keeps the adhesive force ~ d^2 (Thakur et al., Powder Technol. 2016), so the bulk cohesive
/// stress of the fine scale. The resolution study (docs/RESOLUTION.md) supports K = 1 at 3 mm
/// over the screening's design (above): K = 1.5 and K = 2 over-stick.
struct CoarseGraining {
  double radius_m = paper_particle_radius_m;
  double gamma_exponent = 1.0;
  /// The estimator whose angle the campaign calibrates (AorResult::angle_deg).
  HeapEstimator response = HeapEstimator::envelope;
};

/// The AoR coarse graining of a preset. quick keeps K = 2 and the sector angles: its CI tests
/// were written against that heap, and it is a smoke test, not a calibration.
CoarseGraining aor_coarse_graining(Preset p);

/// A preset's AoR bias against the finest resolution the study ran (the paper's 1.5 mm
/// particles): mean(preset) - mean(1.5 mm), in deg, in the preset's own estimator with EPSD
/// rolling, at Table 6 and at Table 6 with the surface energy at its PB low / high level (0.1
/// and 1.0 J/m^2). Measured by the resolution study (docs/RESOLUTION.md, the CSV in
/// docs/resolution/ that a test checks these numbers against); nullopt where the 1.5 mm
/// reference was not run. The paper preset is the reference (0 by definition).
struct ResolutionBias {
  std::optional<double> table6_deg, gamma_low_deg, gamma_high_deg;
  int seeds = 0;            ///< seeds of the preset per point (the fewest)
  int reference_seeds = 0;  ///< seeds of the 1.5 mm reference per point (the fewest)
  /// The same bias over the points of a screening: Liu et al.'s 12 PB runs and their centre
  /// (docs/resolution/aor_corners.csv, bench/aor_exponent.py). A standing column counts at the
  /// angle it reads, as a campaign sees it.
  struct OverDesign {
    int points = 0;
    double mean_deg = 0.0, rms_deg = 0.0, max_abs_deg = 0.0;
    int columns = 0, runs = 0;  ///< standing columns among the preset's runs there
    int seeds = 0, reference_seeds = 0;
  };
  std::optional<OverDesign> pb_design;
};
ResolutionBias aor_resolution_bias(Preset p);

/// The AoR rig at any coarse graining (the presets and the resolution study share it): the
/// paper geometry and protocol with radii r (1 +- 10 %), surface energy x (r / R_paper)^K,
/// settling thresholds of a particle at 2 % of sqrt(g d), and a 36-facet tube above 2.75 mm,
/// 48 below.
AorSpec aor_spec_at(const CoarseGraining& g, const ShapeMix& shapes = ShapeMix::spheres());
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
/// (~920), surface energy x (2/1.5)^2; standard: the same 2 mm spheres with the AoR's
/// exponent, x (2/1.5)^1; paper: 1.5 mm spheres (~2,200). Shear speed 0.02 m/s (10x the
/// physical 0.002 m/s), inertial number < 1e-3 from 50 kPa up; half that speed gives the same
/// strength. The DS resolution study (docs/RESOLUTION.md, "Direct shear"): the 2 mm means agree
/// with 1.25-2.5 mm within 2 SE, but one specimen scatters by ~9 % of its peak (1.25 mm: ~4 %;
/// 3 % would need ~6,500 spheres), so the precision comes from replicate specimens, which buy it
/// more cheaply at 2 mm than finer particles do.
ShearSpec shear_preset(Preset p);

/// Which direct shear rig a campaign validates on: its preset's (above), or `fine`, 1.05 mm
/// spheres (~6,300 in the box, 29 diameters across) at the preset's surface-energy exponent. The
/// DS resolution study (docs/RESOLUTION.md, "Direct shear"): one fine specimen scatters by 1.7 %
/// of its peak at 100 kPa and 2.3 % at 300 (2 mm: 8.7 / 9.3 %) at ~10x the CPU (52-72 s a test),
/// so it gives ~2x the precision per CPU second; its means agree with every coarser radius.
enum class ShearResolution { preset, fine };
inline constexpr double fine_shear_particle_radius_m = 1.05e-3;
/// "preset" or "fine"; throws std::invalid_argument naming the allowed values otherwise.
ShearResolution shear_resolution_from_name(std::string_view name);
ShearSpec shear_preset(Preset p, ShearResolution resolution);
/// The direct shear rig at any coarse graining (the presets and the DS resolution study share
/// it, bench/shear_resolution.sh): radii r (1 +- 10 %), surface energy x (r / R_paper)^K,
/// settling at 2 % of sqrt(g d).
ShearSpec shear_spec_at(double radius_m, double gamma_exponent);

/// The tillage bin of a preset (tillage_rig.hpp) at the preset's AoR coarse graining: radii
/// spread(aor_coarse_graining(p).radius_m, 10 %), surface energy x (r / 1.5 mm)^K and the AoR
/// rig's settling threshold (mean speed ~ 2 % of sqrt(g d)). A parameter set calibrated on a
/// preset reproduces the bulk behaviour only under that preset's coarse graining, so the bin
/// uses the same one. EPSD rolling (the presets' default; a campaign overrides it with its own).
/// Same bin and tool for all three (0.30 x 0.12 x 0.06 m, the 40 mm wing at 30 mm, 0.15 m at
/// 0.5 m/s, compacted to 1,150 kg/m^3); measured on one core (seed 1, docs/MESH.md): quick
/// (4 mm) 4,604 spheres, 51,000 steps, 17-21 s CPU; standard (3 mm) 10,913 spheres, 47,000
/// steps, 46 s CPU; paper (1.5 mm) 87,308 spheres, 90,000 steps, 16 min CPU (its rained fill,
/// 1,182 kg/m^3, needs no press). The draft is not converged in the particle size at this tool
/// scale (8 mm shank): 10.2, 6.3 and 4.3 N at 30 mm and 0.5 m/s (docs/MESH.md).
TillageSpec tillage_preset(Preset p);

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
