#pragma once
/// Particle packing for the rigs: layered rain insertion of non-overlapping particles (spheres,
/// or a mix of sphere / ellipsoid / cone clumps, soil_shapes.hpp) into a cylinder or box from a
/// size distribution, and settling under gravity until the kinetic energy per particle falls
/// below a threshold (or a time cap). Seeded: the same seed gives the same packing bit for bit,
/// different seeds give distinct, statistically equivalent packings.

#include <cstdint>
#include <optional>
#include <string_view>
#include <variant>
#include <vector>

#include "core/rigs/run_control.hpp"
#include "core/rigs/soil_shapes.hpp"
#include "core/world.hpp"

namespace soilcal::core {

/// Radii with weights (for clumps: equivalent-volume radii, see soil_shapes.hpp). Weights are number fractions, or mass
/// fractions (sieve fractions) when `mass_weights` is set; they need not sum to 1.
struct SizeDistribution {
  std::vector<double> radii_m;
  std::vector<double> weights;
  bool mass_weights = false;

  /// One radius (mono-disperse).
  static SizeDistribution single(double radius_m) { return {{radius_m}, {1.0}, false}; }
  /// Throws std::invalid_argument naming the field and the allowed range.
  void validate() const;
  [[nodiscard]] double max_radius_m() const;
  [[nodiscard]] double min_radius_m() const;
  /// Number-weighted mean of r^3 (for mass estimates).
  [[nodiscard]] double mean_cubed_radius_m3() const;
};

/// Vertical cylinder region: axis through (x, y), from z_bottom upwards.
struct CylinderRegion {
  double center_x_m = 0.0;
  double center_y_m = 0.0;
  double radius_m = 0.0;
  double z_bottom_m = 0.0;
};
/// Axis-aligned box region; particles are inserted above lo.z.
struct BoxRegion {
  Vec3 lo_m{};
  Vec3 hi_m{};
};
using FillRegion = std::variant<CylinderRegion, BoxRegion>;

/// How to rain particles into a region.
struct RainSpec {
  FillRegion region = CylinderRegion{};
  SizeDistribution sizes;
  /// Shape fractions (default: spheres only). Sizes are equivalent-volume radii; the rain
  /// check uses each clump's bounding sphere, so clumps never overlap at insertion.
  ShapeMix shapes;
  /// Settled fill height to aim at; the particle count follows from the region's cross-section
  /// and `solid_fraction_estimate` (ignored when `particle_count` or `mass_kg` is set).
  double fill_height_m = 0.0;
  std::optional<std::size_t> particle_count;  ///< insert exactly this many
  std::optional<double> mass_kg;              ///< insert until this mass (needs density_kg_m3)
  double density_kg_m3 = 2650.0;              ///< particle density, for mass targets
  double solid_fraction_estimate = 0.58;      ///< settled solid fraction assumed for fill_height_m
  double layer_area_fraction = 0.42;          ///< projected area fraction per layer, (0, 0.54]
  double wall_clearance_m = 0.0;              ///< extra gap to the region's walls
  double layer_gap_fraction = 0.05;           ///< vertical gap between layers / (2 r_max)
  double initial_speed_m_s = 0.0;             ///< downward speed given to every particle
  double max_height_m = 1.0;                  ///< refuse packings whose column would exceed this
};

/// The particles of a rain packing (not yet in a world), one entry per body.
struct RainPacking {
  std::vector<Vec3> positions_m;         ///< sphere centre / clump centre of mass
  std::vector<double> radii_m;           ///< sphere radius / clump equivalent-volume radius
  std::vector<SoilShape> shapes;         ///< shape of each body
  std::vector<Quaternion> orientations;  ///< template frame -> world (identity for spheres)
  std::vector<double> bounding_radii_m;  ///< radius of the bounding sphere (= radius for spheres)
  double column_top_m = 0.0;             ///< top of the inserted column
  double mass_kg = 0.0;
  std::size_t layers = 0;
};

/// Places non-overlapping particles in horizontal layers (random sequential addition of bounding
/// circles per layer, stacked 2 b_max apart, b_max the largest bounding radius) until the count
/// or mass target is met. Each body's size is drawn from `sizes`, its shape by a quota rule: the
/// shape whose share (of the count, or of the mass when `shapes.by_mass`) after this body would
/// fall furthest below its fraction, so the realised shares stay within one body of the target
/// at every point of the fill; clump orientations are uniformly random (Shoemake) from the
/// seed. A spheres-only mix draws nothing extra: the same packings as before shapes existed.
/// Throws std::invalid_argument for a bad spec (naming the field) or when the column would
/// exceed `max_height_m`.
RainPacking rain_pack(const RainSpec& spec, std::uint64_t seed);

/// Smallest sphere radius of a packing drawn from `sizes` and `shapes` (sets the time step).
double smallest_sphere_radius_m(const SizeDistribution& sizes, const ShapeMix& shapes);
/// Largest bounding radius of a body drawn from `sizes` and `shapes`.
double largest_bounding_radius_m(const SizeDistribution& sizes, const ShapeMix& shapes);

/// The bodies of a world a rig settles and measures: free spheres and clumps. Energies count a
/// clump once, with its own mass and inertia (its member spheres each carry the clump's mass).
struct BodySet {
  std::vector<ParticleId> spheres;
  std::vector<ClumpId> clumps;
  [[nodiscard]] std::size_t size() const { return spheres.size() + clumps.size(); }
};

/// When a granular assembly counts as settled: its translational kinetic energy per particle
/// stays below a threshold. Rotation is left out on purpose: a sphere can keep spinning about a
/// contact normal (no rolling model resists twist), which stores energy but moves nothing.
struct SettleCriterion {
  double ke_per_particle_J = 1e-7;  ///< translational kinetic energy per particle
  double min_time_s = 0.05;         ///< never stop before this
  double max_time_s = 2.0;          ///< time cap: stop even if not settled
  double check_interval_s = 0.01;   ///< how often the energy is evaluated
  /// Throws std::invalid_argument naming the field and the allowed range.
  void validate(std::string_view name) const;
};

/// Outcome of one settling phase.
struct SettleOutcome {
  bool settled = false;  ///< the criterion was met (false: time cap, error or cancel)
  bool cancelled = false;
  bool failed = false;             ///< the engine reported divergence (world.error())
  double time_s = 0.0;             ///< simulated time spent
  double ke_per_particle_J = 0.0;  ///< at the end
};

/// Translational kinetic energy per particle of `ids` (the settling measure); free spheres only.
double kinetic_energy_per_particle_J(const World& world, const std::vector<ParticleId>& ids);
/// Rotational kinetic energy per particle of `ids` (reported, not used to decide).
double rotational_energy_per_particle_J(const World& world, const std::vector<ParticleId>& ids);
/// The same per body (spheres, then clumps: 1/2 m v^2 and 1/2 L.omega of the clump).
double kinetic_energy_per_particle_J(const World& world, const BodySet& bodies);
double rotational_energy_per_particle_J(const World& world, const BodySet& bodies);

/// The fill criterion of a rain: never settled before the top layer (at column_top_m) could
/// have fallen to the floor, sqrt(2 h / g); the cap at least that.
SettleCriterion after_rain(SettleCriterion fill, double column_top_m);

/// Steps `world` until `ids` settle (criterion) or the cap; reports progress as
/// `fraction_from + elapsed / max_time * (fraction_to - fraction_from)` under `phase`.
SettleOutcome settle(World& world, const std::vector<ParticleId>& ids, const SettleCriterion& c,
                     const RunControl& control, std::string_view phase, double fraction_from, double fraction_to);
/// The same for free spheres and clumps (energy per body).
SettleOutcome settle(World& world, const BodySet& bodies, const SettleCriterion& c, const RunControl& control,
                     std::string_view phase, double fraction_from, double fraction_to);

}  // namespace soilcal::core
