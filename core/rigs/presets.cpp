#include "core/rigs/presets.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "core/time_step.hpp"

namespace soilcal::core {
namespace {

// Radii r (1 - s), r, r (1 + s) with number weights 1 : 2 : 1: a little polydispersity keeps
// the packing from crystallising against the walls.
SizeDistribution spread(double r, double s) { return {{r * (1 - s), r, r * (1 + s)}, {1.0, 2.0, 1.0}, false}; }

// Settling threshold: kinetic energy of a particle of mean radius (Table 6 density) moving at
// `speed_m_s`.
double ke_threshold_J(double r, double speed_m_s) {
  const double m = 2650.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  return 0.5 * m * speed_m_s * speed_m_s;
}

// (r / R_paper)^K; K = 2 as a product, the quick preset's value bit for bit
double surface_energy_scale(double r, double k) {
  const double scale = r / paper_particle_radius_m;
  return k == 2.0 ? scale * scale : std::pow(scale, k);
}

}  // namespace

Preset preset_from_name(std::string_view name) {
  if (name == "quick") return Preset::quick;
  if (name == "standard") return Preset::standard;
  if (name == "paper") return Preset::paper;
  throw std::invalid_argument("preset = '" + std::string(name) +
                              "' is not one of the allowed values: quick, standard, paper");
}

std::string_view preset_name(Preset p) {
  switch (p) {
    case Preset::quick: return "quick";
    case Preset::standard: return "standard";
    case Preset::paper: return "paper";
  }
  return "paper";
}

double radius_from_rayleigh_step_m(double t, double rho, double g, double nu) {
  // Liu et al. 2023, Eq. 14 solved for R
  return t * (0.1631 * nu + 0.8766) / (std::numbers::pi * std::sqrt(rho / g));
}

ShapeMix shape_mix_from_name(std::string_view name) {
  if (name == "spheres") return ShapeMix::spheres();
  if (name == "mix") return ShapeMix::equal_thirds();
  if (name == "ellipsoids") return {0.0, 1.0, 0.0, false};
  if (name == "cones") return {0.0, 0.0, 1.0, false};
  throw std::invalid_argument("shapes = '" + std::string(name) +
                              "' is not one of the allowed values: spheres, mix, ellipsoids, cones");
}

CoarseGraining aor_coarse_graining(Preset p) {
  switch (p) {
    case Preset::quick: return {quick_particle_radius_m, 2.0, HeapEstimator::sectors};
    case Preset::standard: return {standard_particle_radius_m, 1.0, HeapEstimator::envelope};
    case Preset::paper: return {paper_particle_radius_m, 1.0, HeapEstimator::envelope};
  }
  return {};
}

// The resolution study's means (docs/RESOLUTION.md; PresetBias.IsTheResolutionStudys and
// PresetBias.OverThePlackettBurmanDesignIsTheCornerStudys recompute them from
// docs/resolution/aor_resolution.csv and aor_corners.csv): quick in `sectors`, standard in
// `envelope`.
ResolutionBias aor_resolution_bias(Preset p) {
  switch (p) {
    case Preset::quick:
      return {9.69, 2.86, 20.59, 6, 2, ResolutionBias::OverDesign{13, 17.17, 21.42, 43.71, 16, 52, 4, 2}};
    case Preset::standard:
      return {-0.41, 1.88, -5.31, 6, 2, ResolutionBias::OverDesign{13, 0.81, 2.50, 5.64, 1, 82, 6, 2}};
    case Preset::paper: return {0.0, 0.0, 0.0, 0, 0, std::nullopt};
  }
  return {};
}

AorSpec aor_spec_at(const CoarseGraining& g, const ShapeMix& shapes) {
  if (!(g.radius_m >= 0.5e-3 && g.radius_m <= 10e-3)) throw std::invalid_argument("radius_m must be in [0.5, 10] mm");
  if (!(g.gamma_exponent >= 0.0 && g.gamma_exponent <= 3.0))
    throw std::invalid_argument("gamma_exponent must be in [0, 3]");
  AorSpec s;
  s.shapes = shapes;
  s.cylinder_diameter_m = 0.080;
  s.cylinder_height_m = 0.250;
  s.fill_height_m = 0.140;
  s.solid_fraction_estimate = 0.42;  // cohesive spheres settle loose (measured 0.40-0.45)
  s.lift_speed_m_s = 0.1;
  const double r = g.radius_m;
  s.sizes = spread(r, 0.1);
  s.surface_energy_scale = surface_energy_scale(r, g.gamma_exponent);
  s.time_step_fraction = 0.25;
  s.cylinder_facets = r > 2.75e-3 ? 36 : 48;
  // settled: mean particle speed ~ 2 % of sqrt(g d) (about 4 mm/s quick, 2.4 mm/s paper)
  const double v_settle = 0.02 * std::sqrt(9.81 * 2.0 * r);
  s.fill_settle.ke_per_particle_J = ke_threshold_J(r, v_settle);
  s.fill_settle.min_time_s = 0.1;
  s.fill_settle.max_time_s = 1.5;
  s.fill_settle.check_interval_s = 0.01;
  s.final_settle = s.fill_settle;
  s.final_settle.min_time_s = 0.05;
  s.final_settle.max_time_s = 2.0;
  s.max_lift_time_s = 3.0;
  s.measure.sectors = 8;
  s.response = g.response;
  std::ostringstream name;
  name.precision(3);
  name << "custom@" << r * 1e3 << "mm,K" << g.gamma_exponent;
  s.preset = name.str();
  return s;
}

AorSpec aor_preset(Preset p, const ShapeMix& shapes) {
  AorSpec s = aor_spec_at(aor_coarse_graining(p), shapes);
  s.preset = std::string(preset_name(p));
  return s;
}

ShearSpec shear_preset(Preset p) {
  const double r = p == Preset::paper ? paper_particle_radius_m : quick_shear_particle_radius_m;
  ShearSpec s = shear_spec_at(r, aor_coarse_graining(p).gamma_exponent);
  s.preset = std::string(preset_name(p));
  return s;
}

ShearResolution shear_resolution_from_name(std::string_view name) {
  if (name == "preset") return ShearResolution::preset;
  if (name == "fine") return ShearResolution::fine;
  throw std::invalid_argument("shear rig = '" + std::string(name) + "' is not one of the allowed values: preset, fine");
}

ShearSpec shear_preset(Preset p, ShearResolution resolution) {
  if (resolution == ShearResolution::preset) return shear_preset(p);
  ShearSpec s = shear_spec_at(fine_shear_particle_radius_m, aor_coarse_graining(p).gamma_exponent);
  s.preset = std::string(preset_name(p)) + "+fine";
  return s;
}

ShearSpec shear_spec_at(double radius_m, double gamma_exponent) {
  if (!(radius_m >= 0.5e-3 && radius_m <= 5e-3)) throw std::invalid_argument("radius_m must be in [0.5, 5] mm");
  if (!(gamma_exponent >= 0.0 && gamma_exponent <= 3.0))
    throw std::invalid_argument("gamma_exponent must be in [0, 3]");
  ShearSpec s;
  const double r = radius_m;
  s.preset = "custom";
  s.sizes = spread(r, 0.1);
  s.surface_energy_scale = surface_energy_scale(r, gamma_exponent);
  s.box_facets = 24;
  s.shear_speed_m_s = 0.02;
  s.shear_displacement_m = 0.006;
  const double v_settle = 0.02 * std::sqrt(9.81 * 2.0 * r);
  s.fill_settle.ke_per_particle_J = ke_threshold_J(r, v_settle);
  s.fill_settle.min_time_s = 0.05;
  s.fill_settle.max_time_s = 1.0;
  return s;
}

TillageSpec tillage_preset(Preset p) {
  TillageSpec s;
  s.preset = std::string(preset_name(p));
  const CoarseGraining g = aor_coarse_graining(p);
  const double r = g.radius_m;
  s.sizes = spread(r, 0.1);
  s.surface_energy_scale = surface_energy_scale(r, g.gamma_exponent);
  s.rolling = RollingChoice::epsd;
  s.bond_length_scale = r / paper_particle_radius_m;         // as the shear rig's mean radius / 1.5 mm
  const double v_settle = 0.02 * std::sqrt(9.81 * 2.0 * r);  // as aor_spec_at
  s.fill_settle.ke_per_particle_J = ke_threshold_J(r, v_settle);
  s.fill_settle.min_time_s = 0.1;
  s.fill_settle.max_time_s = 1.5;
  s.fill_settle.check_interval_s = 0.01;
  return s;
}

PresetReport describe_aor(const AorSpec& s, const SoilParameters& params) {
  s.validate();
  params.validate();
  PresetReport r;
  r.preset = s.preset;
  const double area = std::numbers::pi * 0.25 * s.cylinder_diameter_m * s.cylinder_diameter_m;
  const double vol = 4.0 / 3.0 * std::numbers::pi * s.sizes.mean_cubed_radius_m3();
  r.particles = static_cast<std::size_t>(std::llround(area * s.fill_height_m * s.solid_fraction_estimate / vol));
  r.mean_radius_m = std::cbrt(s.sizes.mean_cubed_radius_m3());
  const Material soil = soil_material(params);
  const double r_min = smallest_sphere_radius_m(s.sizes, s.shapes);  // clump spheres included
  r.rayleigh_time_step_s = rayleigh_time_step_s(r_min, soil.density_kg_m3, shear_modulus_Pa(soil), soil.poisson_ratio);
  const RigContactSetup contacts = rig_contacts(params, s.surface_energy_scale, s.rolling);
  r.time_step_s = rig_time_step_s(soil, contacts.soil_soil, r_min, s.time_step_fraction);
  // typical phases: fall of a column ~2.4x the fill + settling, lift to ~90 % of the fill,
  // final settling
  const double fill = std::sqrt(2.0 * 2.4 * s.fill_height_m / 9.81) + 0.15;
  const double lift = (0.9 * s.fill_height_m + 4.0 * s.sizes.max_radius_m()) / s.lift_speed_m_s;
  r.sim_time_estimate_s = fill + lift + 0.3;
  r.steps_estimate = static_cast<std::uint64_t>(r.sim_time_estimate_s / r.time_step_s);
  r.expected_wall_s = static_cast<double>(r.steps_estimate) * static_cast<double>(r.particles) /
                      (estimated_particle_steps_per_s * s.threads);
  r.surface_energy_scale = s.surface_energy_scale;
  std::ostringstream o;
  o.precision(3);
  o << "preset " << r.preset << ": ~" << r.particles << " particles (mean radius " << r.mean_radius_m * 1e3
    << " mm), step " << r.time_step_s << " s (Rayleigh " << r.rayleigh_time_step_s << " s), ~" << r.steps_estimate
    << " steps, expected ~" << r.expected_wall_s << " s on " << s.threads << " thread(s); surface energy x "
    << r.surface_energy_scale << " ((R / 1.5 mm)^K, presets.hpp)";
  if (!s.shapes.spheres_only())
    o << "; shapes sphere/ellipsoid/cone " << s.shapes.sphere << "/" << s.shapes.ellipsoid << "/" << s.shapes.cone
      << (s.shapes.by_mass ? " by mass" : " by number")
      << " (equivalent-volume radii; step from the smallest clump sphere)";
  r.notes = o.str();
  return r;
}

}  // namespace soilcal::core

namespace soilcal::core {

PresetReport describe_shear(const ShearSpec& s, const SoilParameters& params, double sigma) {
  s.validate();
  params.validate();
  PresetReport r;
  r.preset = s.preset;
  const double a = 0.5 * s.box_diameter_m;
  const double area = s.square_box ? s.box_diameter_m * s.box_diameter_m : std::numbers::pi * a * a;
  const double vol = 4.0 / 3.0 * std::numbers::pi * s.sizes.mean_cubed_radius_m3();
  r.particles = static_cast<std::size_t>(std::llround(area * s.specimen_height_m * s.solid_fraction_estimate / vol));
  r.mean_radius_m = std::cbrt(s.sizes.mean_cubed_radius_m3());
  const Material soil = soil_material(params);
  r.rayleigh_time_step_s =
      rayleigh_time_step_s(s.sizes.min_radius_m(), soil.density_kg_m3, shear_modulus_Pa(soil), soil.poisson_ratio);
  const RigContactSetup c = rig_contacts(params, s.surface_energy_scale, s.rolling);
  r.time_step_s = std::min(rig_time_step_s(soil, c.soil_soil, s.sizes.min_radius_m(), s.time_step_fraction),
                           stressed_time_step_s(soil, c.soil_soil, s.sizes.min_radius_m(), r.mean_radius_m, sigma));
  // filling ~0.25 s, consolidation ~0.15 s, then the shear
  r.sim_time_estimate_s = 0.4 + s.shear_displacement_m / s.shear_speed_m_s;
  r.steps_estimate = static_cast<std::uint64_t>(r.sim_time_estimate_s / r.time_step_s);
  // dense stressed packings cost about 2x more per particle-step than a heap
  r.expected_wall_s = 2.0 * static_cast<double>(r.steps_estimate) * static_cast<double>(r.particles) /
                      (estimated_particle_steps_per_s * s.threads);
  r.surface_energy_scale = s.surface_energy_scale;
  std::ostringstream o;
  o.precision(3);
  o << "preset " << r.preset << " shear at " << sigma / 1e3 << " kPa: ~" << r.particles << " particles (mean radius "
    << r.mean_radius_m * 1e3 << " mm), step " << r.time_step_s << " s (Rayleigh " << r.rayleigh_time_step_s << " s), ~"
    << r.steps_estimate << " steps, expected ~" << r.expected_wall_s << " s on " << s.threads
    << " thread(s); surface energy x " << r.surface_energy_scale;
  r.notes = o.str();
  return r;
}

}  // namespace soilcal::core
