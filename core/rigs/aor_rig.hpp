#pragma once
/// The static angle-of-repose rig (Liu et al. 2023, Sec. 2.5): a 65Mn steel base plate and an open steel
/// cylinder, filled by rain insertion and settled, lifted at constant speed until clear of the
/// heap, settled again, and measured (heap_measure.hpp).
///
/// `run_aor(spec, params, seed, control)` is a pure function of its inputs (no file or network
/// I/O): the same inputs give the same result bit for bit (wall_s aside).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/rigs/heap_measure.hpp"
#include "core/rigs/packing.hpp"
#include "core/rigs/run_control.hpp"
#include "core/rigs/soil_parameters.hpp"

namespace soilcal::core {

/// Rolling resistance as the rigs apply it.
///  - `epsd` (default): the engine's EPSD model (Ai et al. 2011) with the soil-soil coefficient
///    doubled, so that its limiting torque mu_r' R* F_n equals EDEM's mu_r R F_n for equal
///    spheres (R* = R/2); soil-wall contacts have R* = R and keep mu_r. It holds a heap at rest.
///  - `constant_torque`: EDEM's type A (the paper's model), mu_r as given. Its at-rest limiter
///    acts on the spin the step's torques produce, so it holds a heap at rest like static
///    friction (tests/core/liggghts_rolling_test.cpp, AorRig.TypeARollingHoldsTheHeapAtRest).
enum class RollingChoice { epsd, constant_torque };
/// "epsd" or "type_a" (constant_torque: EDEM's name for it); throws std::invalid_argument
/// naming the allowed values.
RollingChoice rolling_choice_from_name(std::string_view name);
std::string_view rolling_choice_name(RollingChoice r);

/// Engine contact settings of a rig from its rolling choice, with the pair properties adjusted.
struct RigContactSetup {
  ContactModels models;
  PairProperties soil_soil;
  PairProperties soil_steel;
};
RigContactSetup rig_contacts(const SoilParameters& p, double surface_energy_scale, RollingChoice rolling);

/// The rigs' time step: the smaller of `fraction` x the Rayleigh step (Liu et al. 2023, Eq. 14) of the
/// smallest particle and a JKR stiffness limit, 0.2 sqrt(m* / k0). Adhesion gives a contact
/// radius at zero load a0 = (9 pi gamma R*^2 / E*)^(1/3) (Liu et al. 2023, Eq. 1 with F = 0), so a normal
/// stiffness k0 = 2 E* a0 that, for soft or very adhesive soil (a0/R > 0.1 at G = 3e6 Pa and the
/// PB high gamma), is far above the Hertz stiffness the Rayleigh step assumes; above about
/// 0.3 sqrt(m*/k0) such packings were seen to gain energy and never settle.
double rig_time_step_s(const Material& soil, const PairProperties& soil_soil, double min_radius_m, double fraction);

/// A further limit for a packing under a confining stress (the shear box): contacts of the
/// smallest particles carrying `chain_factor` x sigma (2 r_mean)^2 have the JKR (Hertz when
/// gamma = 0) contact radius a^3 = 3 R* / (4 E*) (F + 3 pi gamma R* + sqrt(6 pi gamma R* F +
/// (3 pi gamma R*)^2)) and stiffness k = 2 E* a; the step is kept below 0.3 sqrt(m* / k). At
/// 100 kPa the Rayleigh-based step (1.4e-5 s for 2 mm soil spheres, G = 3e7 Pa) blew up in the
/// shear box; 6.8e-6 s did not.
double stressed_time_step_s(const Material& soil, const PairProperties& soil_soil, double min_radius_m,
                            double mean_radius_m, double stress_Pa, double chain_factor = 3.0);

/// Geometry and protocol of one AoR run (a preset fills it; see presets.hpp).
struct AorSpec {
  std::string preset = "custom";       ///< name, reported back
  double cylinder_diameter_m = 0.080;  ///< inner diameter (paper: 80 mm)
  double cylinder_height_m = 0.250;    ///< (paper: 250 mm)
  int cylinder_facets = 36;            ///< the tube is a ring of two-sided steel rectangles, [8, 720]
  double fill_height_m = 0.100;        ///< settled fill aimed at (sets the particle count)
  double lift_speed_m_s = 0.1;         ///< paper: 0.1 m/s
  double lift_clearance_m = 0.0;       ///< lifted until its rim is this far above the heap top; 0 = 2 r_max
  SizeDistribution sizes = SizeDistribution::single(1.5e-3);  ///< equivalent-volume radii
  /// Sphere / ellipsoid / cone clump fractions (soil_shapes.hpp); default spheres only. The
  /// time step and skin follow the smallest sphere, clump members included.
  ShapeMix shapes;
  /// Multiplies both surface energies (the coarse preset's Bond-number scaling, (R/R_paper)^2).
  double surface_energy_scale = 1.0;
  double solid_fraction_estimate = 0.58;  ///< for the particle count from fill_height_m
  double time_step_fraction = 0.2;        ///< of the Rayleigh step (Liu et al. 2023, Eq. 14), (0, 1]
  RollingChoice rolling = RollingChoice::epsd;
  double rolling_damping_ratio = 0.3;  ///< EPSD viscous rolling damping eta_r, [0, 1]
  int threads = 1;                     ///< engine threads
  /// Verlet skin of the neighbour list / smallest sphere radius; none = the engine's 0.2.
  std::optional<double> skin_fraction;
  double max_speed_m_s = 50.0;   ///< divergence bound on any particle speed (engine)
  SettleCriterion fill_settle;   ///< after rain insertion
  SettleCriterion final_settle;  ///< after lifting
  double max_lift_time_s = 5.0;  ///< cap on the lifting phase
  /// After the heap settled and was measured, simulate this much longer and measure again
  /// (AorResult::rest_drift_deg): a heap that creeps (e.g. rolling friction that cannot hold a
  /// spin at rest) changes its angle. 0 = no check. [0, 10] s.
  double rest_check_s = 0.0;
  HeapMeasureSpec measure;  ///< sectors, flank rule
  /// The estimator reported as the run's angle (AorResult::response_deg); the others stay in
  /// AorResult::estimates.
  HeapEstimator response = HeapEstimator::sectors;
  /// Throws std::invalid_argument naming the field and the allowed range.
  void validate() const;
};

/// The fraction of the fill height above which the lifted column counts as standing.
inline constexpr double kStandingColumnFraction = 0.9;

/// Outcome of one AoR run. `ok == false`: `error` says why (divergence, cancel); the
/// measurement fields are then unset.
struct AorResult {
  bool ok = false;
  bool cancelled = false;
  std::string error;
  std::string preset;
  std::uint64_t seed = 0;
  double aor_deg = 0.0;                                      ///< mean of the sector angles
  double aor_sd_deg = 0.0;                                   ///< sd of the sector angles
  std::vector<std::optional<double>> sectors_deg;            ///< per sector (none: too few flank points)
  double silhouette_deg = 0.0;                               ///< mean of the 4 side-view flank angles
  std::vector<std::optional<double>> silhouette_flanks_deg;  ///< -x, +x, -y, +y
  /// Every heap estimator's reading (heap_measure.hpp: sectors = aor_deg, silhouette, flanks,
  /// views, envelope, centroid), in the order of all_heap_estimators.
  std::vector<HeapEstimate> estimates;
  HeapEstimator response = HeapEstimator::sectors;  ///< the spec's
  /// The response estimator's angle; none when the heap gave it nothing to fit.
  std::optional<double> response_deg;
  /// One estimator's angle; none when the heap gave it nothing to fit.
  [[nodiscard]] std::optional<double> angle_deg(HeapEstimator e) const;
  double heap_height_m = 0.0;
  double base_radius_m = 0.0;
  std::size_t particles = 0;     ///< bodies (free spheres + clumps)
  std::size_t sphere_count = 0;  ///< spheres, clump members included
  std::size_t clump_count = 0;
  double mass_kg = 0.0;
  double fill_height_m = 0.0;  ///< settled fill before lifting (top of the column)
  /// The column kept >= kStandingColumnFraction of its fill height after the lift: no heap
  /// formed, and the flank angle is the column's wall, not an angle of repose. A cone of the
  /// column's volume reaches 90 % of an H = 4 r0 column only above ~63 deg, so the response
  /// saturates there (issue 14: strong cohesion at coarse resolution).
  bool column_stands = false;
  double sim_time_s = 0.0;
  double wall_s = 0.0;
  std::uint64_t steps = 0;
  double time_step_s = 0.0;
  double rayleigh_time_step_s = 0.0;
  double fill_time_s = 0.0;  ///< simulated time of each phase
  double lift_time_s = 0.0;
  double settle_time_s = 0.0;
  bool fill_settled = false;  ///< KE criterion met before the cap
  bool final_settled = false;
  double final_ke_per_particle_J = 0.0;  ///< translational, after settling (before any rest check)
  /// With AorSpec::rest_check_s > 0: the response angle after the check minus the one before
  /// (the reported angles are the later ones), and the kinetic energy per particle at its end.
  std::optional<double> rest_drift_deg;
  double rest_check_ke_per_particle_J = 0.0;
  double final_rotational_ke_per_particle_J = 0.0;
  HeapMeasurement measurement;    ///< profiles and fits (for the picture)
  std::vector<Vec3> positions_m;  ///< final sphere centres, clump members included
  std::vector<double> radii_m;    ///< their radii
};

/// Runs the rig. Throws std::invalid_argument before simulating if `spec` or `params` is
/// invalid; never throws once the simulation has started (errors go into the result).
AorResult run_aor(const AorSpec& spec, const SoilParameters& params, std::uint64_t seed,
                  const RunControl& control = {});

}  // namespace soilcal::core
