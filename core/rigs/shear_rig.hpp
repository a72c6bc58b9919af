#pragma once
/// The direct shear rig (Liu et al. 2023, Sec. 2.7 and 3.4): a split steel box (default cylindrical,
/// 61.8 mm diameter, 20 mm specimen split at mid-height, as the ZJ-type apparatus; a square box
/// as an option), packed by rain, consolidated by a servo-controlled top plate to the normal
/// stress, then sheared by moving the lower half at constant speed while the upper half is held
/// and the servo keeps the normal stress. Records shear stress against displacement, the peak
/// and the residual strength.
///
/// Shear speed: the physical 0.002 m/s would cost ~3 s of simulated time per millimetre. The
/// rig allows faster shearing while the test stays quasi-static, judged by the inertial number
/// I = gamma_dot d sqrt(rho / sigma) (GDR MiDi 2004), gamma_dot = v / h_band with the shear band
/// h_band = min(specimen height, 10 mean diameters). I <= 1e-3 is the quasi-static regime; above
/// it the result carries a warning (or, with `refuse_inertial_number_above`, the run is refused).
///
/// Bonds (SoilParameters::bonds_enabled = 1, core/rigs/bonding.hpp): formed once, when the
/// consolidation is reached, just before shearing, between soil spheres only. Then they measure
/// the shear, not the compaction: bonds formed in the loose fill would be stretched, sheared and
/// partly broken by the consolidation (the plate moves by millimetres, more than the stretch at
/// break of stiff bonds), so the strength would depend on the consolidation path, and the
/// specimen's density under the servo would depend on the bonds. The paper's EDEM run formed them
/// at 1.5 s, when the particles were generated and before the plate loaded (Sec. 3.4); with
/// its soft Table 6 bonds (8 cm stretch at break) the loading hardly strained them, so forming
/// them after consolidation is the same specimen for those bonds and the clean one for stiff
/// bonds. A bond set the contact time step cannot carry shortens the step before simulating (up
/// to 10 reductions by 0.8, with a warning naming both steps); only a set that even 0.11 x the
/// step cannot carry gives ok = false, with the error naming the stiffness.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/rigs/aor_rig.hpp"
#include "core/rigs/bonding.hpp"
#include "core/rigs/packing.hpp"
#include "core/rigs/run_control.hpp"
#include "core/rigs/soil_parameters.hpp"

namespace soilcal::core {

struct ShearSpec {
  std::string preset = "custom";
  double box_diameter_m = 0.0618;    ///< inner diameter (or side of the square box)
  bool square_box = false;           ///< square box of side box_diameter_m
  double specimen_height_m = 0.020;  ///< consolidated specimen, split at mid-height
  /// Vertical gap between the halves, centred on the split; < 0: one mean particle radius (half a
  /// diameter: no particle passes, and none is pinched between the two rims).
  double split_gap_m = -1.0;
  int box_facets = 24;  ///< facets of the cylindrical rings, [8, 720]
  SizeDistribution sizes = SizeDistribution::single(1.5e-3);
  double surface_energy_scale = 1.0;      ///< Bond-number scaling (see presets.hpp)
  double solid_fraction_estimate = 0.52;  ///< of the consolidated specimen, sets the count
  double time_step_fraction = 0.25;       ///< of the Rayleigh step, (0, 1]
  RollingChoice rolling = RollingChoice::epsd;
  double rolling_damping_ratio = 0.3;
  int threads = 1;
  double max_speed_m_s = 50.0;  ///< divergence bound (engine)
  SettleCriterion fill_settle;  ///< after rain insertion
  double consolidation_min_time_s = 0.05;
  double consolidation_max_time_s = 0.6;
  double consolidation_tolerance = 0.03;  ///< |sigma - target| / target to accept, (0, 1)
  /// Top plate speed limit under servo control. Most of the consolidation is the plate crossing
  /// the loose fill (~30 % of the height) at this speed; 0.1 m/s (was 0.05) halves that part and
  /// leaves the consolidated height within 0.5 % (quick preset, 100 kPa: 22.88 vs 22.95 mm).
  double servo_max_speed_m_s = 0.1;
  /// Plate speed down to the settled fill before the servo; it stops 0.2 r_max above the highest
  /// particle, so this touches nothing (2 m/s, was 0.2: saves ~0.075 s of simulated time).
  double approach_speed_m_s = 2.0;
  double shear_speed_m_s = 0.01;              ///< lower half speed (physical: 0.002)
  double shear_displacement_m = 0.006;        ///< total displacement (~10 % of the diameter)
  double record_interval_m = 1e-4;            ///< curve sampling in displacement (each point: mean over it)
  double residual_fraction = 0.25;            ///< residual = mean tau over the last part of the curve, (0, 1)
  double max_inertial_number = 1e-3;          ///< warn above
  bool refuse_inertial_number_above = false;  ///< refuse (throw) instead of warning
  /// Bond disk radius scale (bonding.hpp); < 0: mean particle radius / 1.5 mm (the paper's R).
  double bond_length_scale = -1.0;
  /// Throws std::invalid_argument naming the field and the allowed range.
  void validate() const;
};

struct ShearCurvePoint {
  double displacement_m = 0.0;
  double shear_stress_Pa = 0.0;        ///< force on the held upper half (ring + plate) along x / area
  double lower_shear_stress_Pa = 0.0;  ///< minus the force on the driven lower half (ring + base) / area
  double normal_stress_Pa = 0.0;       ///< servo plate force / area
  double plate_z_m = 0.0;              ///< top plate height (dilatancy)
};

struct ShearResult {
  bool ok = false;
  bool cancelled = false;
  std::string error;
  std::string preset;
  std::uint64_t seed = 0;
  double normal_stress_target_Pa = 0.0;
  double normal_stress_mean_Pa = 0.0;  ///< measured during shearing
  double peak_shear_Pa = 0.0;
  double peak_displacement_m = 0.0;
  double residual_shear_Pa = 0.0;
  double inertial_number = 0.0;
  std::vector<std::string> warnings;
  std::vector<ShearCurvePoint> curve;
  /// Intact bonds at the end of each curve interval, one per curve point; empty without bonds.
  std::vector<std::size_t> intact_bonds;
  double specimen_height_m = 0.0;  ///< after consolidation (plate height)
  double area_m2 = 0.0;            ///< nominal area used for the stresses
  std::size_t particles = 0;
  double sim_time_s = 0.0;
  double wall_s = 0.0;
  std::uint64_t steps = 0;
  double time_step_s = 0.0;
  bool consolidated = false;  ///< stress within tolerance before the cap
  // bonds (zero without): formed after consolidation, broken during shearing
  bool bonds_enabled = false;  ///< params.bonds_enabled
  std::size_t bonds_formed = 0;
  std::size_t bonds_broken = 0;         ///< total = normal + shear
  std::size_t bonds_broken_normal = 0;  ///< sigma_max exceeded (tension + bending, Liu et al. 2023, Eq. 12)
  std::size_t bonds_broken_shear = 0;   ///< tau_max exceeded (shear + twist, Liu et al. 2023, Eq. 13)
  double bond_disk_radius_m = 0.0;      ///< as applied (scaled, bonding.hpp)
};

/// One direct shear test at `normal_stress_Pa`. Throws std::invalid_argument for bad input
/// before simulating; never throws once running (errors go into the result).
ShearResult run_shear(const ShearSpec& spec, const SoilParameters& params, double normal_stress_Pa, std::uint64_t seed,
                      const RunControl& control = {});

struct ShearSeriesResult {
  bool ok = false;
  bool cancelled = false;
  std::string error;
  std::vector<ShearResult> points;  ///< one per normal stress, in the given order
  double wall_s = 0.0;
};

/// Runs one test per normal stress (same seed: the same packing before loading). Progress
/// fractions are spread over the points. The Mohr-Coulomb fit is doe::fit_envelope's (the
/// service fits the points; core/ knows no statistics).
ShearSeriesResult run_shear_series(const ShearSpec& spec, const SoilParameters& params,
                                   const std::vector<double>& normal_stresses_Pa, std::uint64_t seed,
                                   const RunControl& control = {});

}  // namespace soilcal::core
