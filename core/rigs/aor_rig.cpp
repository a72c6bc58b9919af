#include "core/rigs/aor_rig.hpp"

#include "core/range_error.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "core/time_step.hpp"

namespace soilcal::core {
namespace {

[[noreturn]] void fail(const std::string& field, double v, const std::string& range) {
  throw_out_of_range("aor." + field, v, range);
}

double highest_top_m(const World& w, const std::vector<ParticleId>& ids) {
  double top = -1e300;
  for (ParticleId id : ids) top = std::max(top, w.position_m(id).z + w.radius_m(id));
  return top;
}

}  // namespace

RollingChoice rolling_choice_from_name(std::string_view name) {
  if (name == "epsd") return RollingChoice::epsd;
  if (name == "type_a") return RollingChoice::constant_torque;
  throw std::invalid_argument("rolling model '" + std::string(name) + "' is not known (allowed: epsd, type_a)");
}

std::string_view rolling_choice_name(RollingChoice r) { return r == RollingChoice::epsd ? "epsd" : "type_a"; }

RigContactSetup rig_contacts(const SoilParameters& p, double scale, RollingChoice rolling) {
  RigContactSetup c;
  c.models.normal = NormalModel::jkr;
  c.soil_soil = soil_soil_properties(p, scale);
  c.soil_steel = soil_steel_properties(p, scale);
  // JKR with no surface energy is Hertz; the Hertz kernel skips the JKR root solve
  if (c.soil_soil.surface_energy_J_m2 == 0.0 && c.soil_steel.surface_energy_J_m2 == 0.0)
    c.models.normal = NormalModel::hertz;
  if (rolling == RollingChoice::epsd) {
    c.models.rolling = RollingModel::epsd;
    c.soil_soil.rolling_friction *= 2.0;  // EPSD arm R* = R/2 for equal spheres; EDEM's arm is R
  } else {
    c.models.rolling = RollingModel::constant_torque;
  }
  return c;
}

double rig_time_step_s(const Material& soil, const PairProperties& ss, double r_min, double fraction) {
  const double rayleigh = rayleigh_time_step_s(r_min, soil.density_kg_m3, shear_modulus_Pa(soil), soil.poisson_ratio);
  double dt = fraction * rayleigh;
  if (ss.surface_energy_J_m2 > 0.0) {
    const double e_star = effective_youngs_modulus_Pa(soil, soil);
    const double r_star = 0.5 * r_min;
    const double m_star = 0.5 * soil.density_kg_m3 * 4.0 / 3.0 * std::numbers::pi * r_min * r_min * r_min;
    const double a0 = jkr_zero_load_contact_radius_m(ss.surface_energy_J_m2, r_star, e_star);
    dt = std::min(dt, 0.2 * std::sqrt(m_star / (2.0 * e_star * a0)));
  }
  return dt;
}

double stressed_time_step_s(const Material& soil, const PairProperties& ss, double r_min, double r_mean, double stress,
                            double chain_factor) {
  const double e_star = effective_youngs_modulus_Pa(soil, soil);
  const double r_star = 0.5 * r_min;
  const double m_star = 0.5 * soil.density_kg_m3 * 4.0 / 3.0 * std::numbers::pi * r_min * r_min * r_min;
  const double f = chain_factor * stress * 4.0 * r_mean * r_mean;
  const double p = 3.0 * std::numbers::pi * ss.surface_energy_J_m2 * r_star;  // JKR pull-off
  const double a = std::cbrt(3.0 * r_star / (4.0 * e_star) * (f + p + std::sqrt(2.0 * p * f + p * p)));
  return 0.3 * std::sqrt(m_star / (2.0 * e_star * a));
}

void AorSpec::validate() const {
  sizes.validate();
  if (!(cylinder_diameter_m > 0.0 && cylinder_diameter_m <= 10.0))
    fail("cylinder_diameter_m", cylinder_diameter_m, "(0, 10]");
  if (!(cylinder_height_m > 0.0 && cylinder_height_m <= 10.0)) fail("cylinder_height_m", cylinder_height_m, "(0, 10]");
  if (cylinder_facets < 8 || cylinder_facets > 720) fail("cylinder_facets", cylinder_facets, "[8, 720]");
  if (!(fill_height_m > 0.0 && fill_height_m < cylinder_height_m))
    fail("fill_height_m", fill_height_m, "(0, cylinder_height_m)");
  if (!(lift_speed_m_s > 0.0 && lift_speed_m_s <= 10.0)) fail("lift_speed_m_s", lift_speed_m_s, "(0, 10]");
  if (!(lift_clearance_m >= 0.0)) fail("lift_clearance_m", lift_clearance_m, "[0, inf)");
  if (!(surface_energy_scale > 0.0 && surface_energy_scale <= 1e4))
    fail("surface_energy_scale", surface_energy_scale, "(0, 1e4]");
  if (!(solid_fraction_estimate > 0.05 && solid_fraction_estimate <= 0.74))
    fail("solid_fraction_estimate", solid_fraction_estimate, "(0.05, 0.74]");
  if (!(time_step_fraction > 0.0 && time_step_fraction <= 1.0))
    fail("time_step_fraction", time_step_fraction, "(0, 1]");
  if (threads < 1 || threads > 256) fail("threads", threads, "[1, 256]");
  if (skin_fraction && !(*skin_fraction > 0.0 && *skin_fraction <= 2.0))
    fail("skin_fraction", *skin_fraction, "(0, 2]");
  if (!(max_speed_m_s > 0.0)) fail("max_speed_m_s", max_speed_m_s, "(0, inf)");
  if (!(rolling_damping_ratio >= 0.0 && rolling_damping_ratio <= 1.0))
    fail("rolling_damping_ratio", rolling_damping_ratio, "[0, 1]");
  if (!(max_lift_time_s > 0.0 && max_lift_time_s <= 1e3)) fail("max_lift_time_s", max_lift_time_s, "(0, 1e3]");
  if (!(rest_check_s >= 0.0 && rest_check_s <= 10.0)) fail("rest_check_s", rest_check_s, "[0, 10]");
  shapes.validate("aor.shapes");
  if (!(2.0 * largest_bounding_radius_m(sizes, shapes) * 4.0 < cylinder_diameter_m))
    fail("sizes.radii_m (largest bounding radius)", largest_bounding_radius_m(sizes, shapes),
         "(0, cylinder_diameter_m / 8]");
  fill_settle.validate("aor.fill_settle");
  final_settle.validate("aor.final_settle");
  measure.validate();
}

namespace {

RainPacking pack_tube(const AorSpec& spec, const SoilParameters& params, std::uint64_t seed) {
  RainSpec rain;
  rain.region = CylinderRegion{0.0, 0.0, 0.5 * spec.cylinder_diameter_m, 0.0};
  rain.sizes = spec.sizes;
  rain.shapes = spec.shapes;
  rain.fill_height_m = spec.fill_height_m;
  rain.density_kg_m3 = params.density_kg_m3;
  rain.solid_fraction_estimate = spec.solid_fraction_estimate;
  rain.wall_clearance_m = 0.05 * largest_bounding_radius_m(spec.sizes, spec.shapes);
  // the open tube can be filled from above its rim: the top layers of the rain may start above it
  // (clumps rain as bounding spheres, fewer per layer and layers further apart: the column
  // grows about as the squared bounding factor, 2.5x for cones)
  const double bounding = spec.shapes.max_bounding_factor();
  rain.max_height_m = 2.0 * spec.cylinder_height_m * std::max(1.0, bounding * bounding);
  return rain_pack(rain, seed);
}

// The steel plate and the tube: a ring of two-sided rectangles whose inner faces are tangent to
// the circle of radius rc (so outflow under the rim, and particles outside it, meet a real wall).
std::vector<WallId> add_plate_and_tube(World& world, const AorSpec& spec, MaterialId steel) {
  world.add_wall("plate", PlaneWall{{0, 0, 0}, {0, 0, 1}}, steel);
  const double rc = 0.5 * spec.cylinder_diameter_m;
  std::vector<WallId> tube;
  const int nf = spec.cylinder_facets;
  const double half_width = rc * std::tan(std::numbers::pi / nf);
  const double half_h = 0.5 * spec.cylinder_height_m;
  for (int k = 0; k < nf; ++k) {
    const double phi = 2.0 * std::numbers::pi * k / nf;
    const Vec3 radial{std::cos(phi), std::sin(phi), 0.0};
    tube.push_back(
        world.add_wall("cylinder." + std::to_string(k),
                       RectangleWall{rc * radial + Vec3{0, 0, half_h}, -radial, {0, 0, 1}, half_h, half_width}, steel));
  }
  return tube;
}

struct AorBodies {
  std::vector<ParticleId> ids;  // every sphere, clump members included (tops, measurement)
  BodySet bodies;
  double body_radius_sum_m = 0.0;
};

// Spheres, and clumps of the unit templates scaled by their equivalent radius.
AorBodies add_bodies(World& world, const AorSpec& spec, const RainPacking& pack, MaterialId soil) {
  std::array<std::optional<TemplateId>, 3> templates;
  for (SoilShape sh : all_soil_shapes)
    if (sh != SoilShape::sphere && spec.shapes.fraction(sh) > 0.0)
      templates[static_cast<std::size_t>(sh)] = world.add_clump_template(soil_shape_info(sh).unit);
  AorBodies out;
  out.ids.reserve(pack.positions_m.size());
  for (std::size_t i = 0; i < pack.positions_m.size(); ++i) {
    out.body_radius_sum_m += pack.radii_m[i];
    if (pack.shapes[i] == SoilShape::sphere) {
      SphereSpec sp;
      sp.position_m = pack.positions_m[i];
      sp.radius_m = pack.radii_m[i];
      sp.material = soil;
      out.ids.push_back(world.add_sphere(sp));
      out.bodies.spheres.push_back(out.ids.back());
      continue;
    }
    ClumpSpec cs;
    cs.shape = *templates[static_cast<std::size_t>(pack.shapes[i])];
    cs.position_m = pack.positions_m[i];
    cs.orientation = pack.orientations[i];
    cs.material = soil;
    cs.scale = pack.radii_m[i];
    const ClumpId c = world.add_clump(cs);
    out.bodies.clumps.push_back(c);
    for (ParticleId m : world.clump_spheres(c)) out.ids.push_back(m);
  }
  return out;
}

// One run after the scene is built: each phase returns why it stopped the run (nullopt: go on).
struct AorRun {
  const AorSpec& spec;
  const RunControl& control;
  World& world;
  const AorBodies& b;
  AorResult& res;

  using Stop = std::optional<std::string>;

  Stop engine_error() const { return world.error() ? world.error()->message : std::string("the simulation stopped"); }
  Stop stopped(const SettleOutcome& o) {
    if (o.cancelled) {
      res.cancelled = true;
      return "cancelled";
    }
    if (o.failed) return engine_error();
    return std::nullopt;
  }

  // the rain falls and settles (never before the top layer could have landed)
  Stop fill(const RainPacking& pack) {
    const SettleOutcome o =
        settle(world, b.bodies, after_rain(spec.fill_settle, pack.column_top_m), control, "filling", 0.0, 0.3);
    if (Stop why = stopped(o)) return why;
    res.fill_settled = o.settled;
    res.fill_time_s = o.time_s;
    control.phase_done("filling", world);
    res.fill_height_m = highest_top_m(world, b.ids);
    return std::nullopt;
  }

  // the tube rises until its rim clears the heap's top by the clearance
  Stop lift(const std::vector<WallId>& tube) {
    const double r_max = largest_bounding_radius_m(spec.sizes, spec.shapes);
    const double clearance = spec.lift_clearance_m > 0.0 ? spec.lift_clearance_m : 2.0 * r_max;
    for (WallId w : tube) world.set_wall_velocity(w, {0, 0, spec.lift_speed_m_s});
    const double dt = world.time_step_s();
    const auto max_lift_steps = static_cast<std::uint64_t>(std::llround(spec.max_lift_time_s / dt));
    const auto check = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(0.005 / dt)));
    const double expected_lift = (res.fill_height_m + clearance) / spec.lift_speed_m_s;
    control.report("lifting", 0.3);
    double lifted = 0.0;
    for (std::uint64_t k = 1; k <= max_lift_steps; ++k) {
      if (control.cancelled()) {
        res.cancelled = true;
        return "cancelled";
      }
      if (!world.step()) return engine_error();
      control.stepped("lifting", world);
      lifted = static_cast<double>(k) * dt * spec.lift_speed_m_s;
      if (k % check == 0) {
        control.report("lifting", 0.3 + 0.4 * std::min(1.0, static_cast<double>(k) * dt / expected_lift));
        if (lifted > highest_top_m(world, b.ids) + clearance) break;
      }
    }
    for (WallId w : tube) world.set_wall_velocity(w, {});
    res.lift_time_s = lifted / spec.lift_speed_m_s;
    control.phase_done("lifting", world);
    return std::nullopt;
  }

  Stop settle_heap() {
    const SettleOutcome o = settle(world, b.bodies, spec.final_settle, control, "settling", 0.7, 0.95);
    if (Stop why = stopped(o)) return why;
    res.final_settled = o.settled;
    res.settle_time_s = o.time_s;
    control.phase_done("settling", world);
    res.final_ke_per_particle_J = o.ke_per_particle_J;
    res.final_rotational_ke_per_particle_J = rotational_energy_per_particle_J(world, b.bodies);
    return std::nullopt;
  }

  // the settled heap is left alone for `seconds` and measured again (AorSpec::rest_check_s)
  Stop rest_check(double seconds) {
    const double before = *res.response_deg;
    const auto steps = static_cast<std::uint64_t>(std::llround(seconds / world.time_step_s()));
    for (std::uint64_t k = 0; k < steps; ++k) {
      if (control.cancelled()) {
        res.cancelled = true;
        return "cancelled";
      }
      if (!world.step()) return engine_error();
      control.stepped("settling", world);
    }
    res.rest_check_ke_per_particle_J = kinetic_energy_per_particle_J(world, b.bodies);
    if (Stop why = measure()) return why;
    res.rest_drift_deg = *res.response_deg - before;
    return std::nullopt;
  }

  Stop measure() {
    control.report("measuring", 0.95);
    res.positions_m.clear();
    res.radii_m.clear();
    res.silhouette_flanks_deg.clear();
    res.positions_m.reserve(b.ids.size());
    res.radii_m.reserve(b.ids.size());
    for (ParticleId id : b.ids) {
      res.positions_m.push_back(world.position_m(id));
      res.radii_m.push_back(world.radius_m(id));
    }
    // clump spheres are measured as spheres; the bins stay one body radius wide (for spheres
    // this is measure_heap's own default, left to it so sphere runs stay bit for bit)
    HeapMeasureSpec measure = spec.measure;
    if (measure.bin_width_m == 0.0 && !b.bodies.clumps.empty())
      measure.bin_width_m = b.body_radius_sum_m / static_cast<double>(b.bodies.size());
    res.measurement = measure_heap(res.positions_m, res.radii_m, measure);
    const HeapMeasurement& m = res.measurement;
    if (m.valid_sectors == 0)
      return "no sector of the heap has a flank to fit (heap height " + format_number(m.heap_height_m) + " m)";
    res.aor_deg = m.aor_deg;
    res.aor_sd_deg = m.aor_sd_deg;
    res.sectors_deg = m.sectors_deg;
    res.silhouette_deg = m.silhouette_deg;
    for (const FlankFit& f : m.silhouette_fits) res.silhouette_flanks_deg.push_back(f.angle_deg);
    res.estimates = heap_estimates(m);
    res.heap_height_m = m.heap_height_m;
    res.base_radius_m = m.base_radius_m;
    res.column_stands = m.heap_height_m >= kStandingColumnFraction * (res.fill_height_m - measure.base_z_m);
    res.response = spec.response;
    res.response_deg = res.angle_deg(spec.response);
    if (!res.response_deg)
      return "the response estimator '" + std::string(heap_estimator_name(spec.response)) +
             "' found nothing to fit on the heap (heap height " + format_number(m.heap_height_m) + " m)";
    return std::nullopt;
  }
};

}  // namespace

std::optional<double> AorResult::angle_deg(HeapEstimator e) const {
  for (const HeapEstimate& h : estimates)
    if (h.estimator == e) return h.deg;
  return std::nullopt;
}

AorResult run_aor(const AorSpec& spec, const SoilParameters& params, std::uint64_t seed, const RunControl& control) {
  spec.validate();
  params.validate();
  const auto t0 = std::chrono::steady_clock::now();
  AorResult res;
  res.preset = spec.preset;
  res.seed = seed;

  // ---- scene ----
  const RainPacking pack = pack_tube(spec, params, seed);
  RigContactSetup contacts = rig_contacts(params, spec.surface_energy_scale, spec.rolling);
  contacts.soil_soil.rolling_damping_ratio = contacts.soil_steel.rolling_damping_ratio = spec.rolling_damping_ratio;
  WorldSettings ws;
  ws.models = contacts.models;
  // the smallest sphere, also inside a clump, sets step and skin: the engine refuses a step
  // above its Rayleigh step, and the JKR limit of a clump's smallest sphere is no looser (its
  // contact sees the clump's reduced mass at that lever arm, of the order of that sphere's own mass)
  const double r_min = smallest_sphere_radius_m(spec.sizes, spec.shapes);
  ws.time_step_s = rig_time_step_s(soil_material(params), contacts.soil_soil, r_min, spec.time_step_fraction);
  ws.threads = spec.threads;
  if (spec.skin_fraction) ws.skin_m = *spec.skin_fraction * r_min;
  ws.max_speed_m_s = spec.max_speed_m_s;
  World world(ws);
  const MaterialId soil = world.add_material(soil_material(params));
  const MaterialId steel = world.add_material(steel_65mn());
  world.set_pair_properties(soil, soil, contacts.soil_soil);
  world.set_pair_properties(soil, steel, contacts.soil_steel);
  const std::vector<WallId> tube = add_plate_and_tube(world, spec, steel);
  const AorBodies bodies = add_bodies(world, spec, pack, soil);
  world.initialize();
  res.particles = bodies.bodies.size();
  res.sphere_count = bodies.ids.size();
  res.clump_count = bodies.bodies.clumps.size();
  res.mass_kg = pack.mass_kg;
  res.time_step_s = world.time_step_s();
  res.rayleigh_time_step_s = world.rayleigh_time_step_s();

  AorRun run{spec, control, world, bodies, res};
  std::optional<std::string> stop = run.fill(pack);
  if (!stop) stop = run.lift(tube);
  if (!stop) stop = run.settle_heap();
  if (!stop) stop = run.measure();
  if (!stop && spec.rest_check_s > 0.0) stop = run.rest_check(spec.rest_check_s);
  res.ok = !stop;
  if (stop) res.error = *stop;
  res.sim_time_s = world.time_s();
  res.steps = world.steps();
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (res.ok) control.report("measuring", 1.0);
  return res;
}

}  // namespace soilcal::core
