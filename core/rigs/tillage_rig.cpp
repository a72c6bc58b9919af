// The tillage rig: fill and settle a soil bin, place the tool behind its rear wall at the
// working depth, pull it along +x and record the soil's force on it.
#include "core/rigs/tillage_rig.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <string_view>

#include "core/range_error.hpp"
#include "core/walls/triangle_mesh.hpp"

namespace soilcal::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void check_positive(std::string_view field, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) throw_out_of_range(field, v, {'(', 0, kInf, ')'});
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// The highest particle top of each column over [x0, x1] x [0, width]: nx x ny columns (index
// iy * nx + ix), empty columns at 0.
std::vector<double> column_tops(const World& world, const std::vector<ParticleId>& ids, double x0, double x1,
                                double width, int nx, int ny) {
  std::vector<double> top(static_cast<std::size_t>(nx * ny), 0.0);
  for (const ParticleId id : ids) {
    const Vec3 x = world.position_m(id);
    if (x.x < x0 || x.x >= x1) continue;
    const int ix = std::clamp(static_cast<int>((x.x - x0) / (x1 - x0) * nx), 0, nx - 1);
    const int iy = std::clamp(static_cast<int>(x.y / width * ny), 0, ny - 1);
    double& t = top[static_cast<std::size_t>(iy * nx + ix)];
    t = std::max(t, x.z + world.radius_m(id));
  }
  return top;
}

// Median over columns of 4 r_max of the highest particle top: the surface a tool depth is
// measured from (robust to a few particles resting on the walls' rims).
double settled_surface_z(const World& world, const std::vector<ParticleId>& ids, const TillageSpec& spec) {
  const double cell = 4.0 * spec.sizes.max_radius_m();
  const int nx = std::max(1, static_cast<int>(spec.bin_length_m / cell));
  const int ny = std::max(1, static_cast<int>(spec.bin_width_m / cell));
  return median(column_tops(world, ids, 0.0, spec.bin_length_m, spec.bin_width_m, nx, ny));
}

// The surface per y bin (2 r_max) of the strip [x0, x1], median over x bins (2 r_max).
std::vector<double> surface_across(const World& world, const std::vector<ParticleId>& ids, const TillageSpec& spec,
                                   double x0, double x1) {
  const double cell = 2.0 * spec.sizes.max_radius_m();
  const int nx = std::max(1, static_cast<int>((x1 - x0) / cell));
  const int ny = std::max(1, static_cast<int>(spec.bin_width_m / cell));
  const std::vector<double> top = column_tops(world, ids, x0, x1, spec.bin_width_m, nx, ny);
  std::vector<double> across;
  for (int iy = 0; iy < ny; ++iy) across.push_back(median({top.begin() + iy * nx, top.begin() + (iy + 1) * nx}));
  return across;
}

MeanSd mean_sd(const std::vector<double>& v) {
  MeanSd s;
  s.samples = v.size();
  if (v.empty()) return s;
  for (double x : v) s.mean += x / static_cast<double>(v.size());
  if (v.size() > 1) {
    double ss = 0.0;
    for (double x : v) ss += (x - s.mean) * (x - s.mean);
    s.sd = std::sqrt(ss / static_cast<double>(v.size() - 1));
  }
  return s;
}

// The stationary part of the pull: the samples past (1 - stationary_fraction) of the travel.
void stationary_statistics(const TillageSpec& spec, TillageResult& res) {
  std::vector<double> draft, vertical, lateral;
  const double from = (1.0 - spec.stationary_fraction) * spec.travel_m;
  for (const TillageSample& s : res.series) {
    if (s.distance_m < from) continue;
    draft.push_back(s.draft_N);
    vertical.push_back(s.vertical_N);
    lateral.push_back(s.lateral_N);
  }
  res.draft_N = mean_sd(draft);
  res.vertical_N = mean_sd(vertical);
  res.lateral_N = mean_sd(lateral);
}

}  // namespace

void SubsoilerShape::validate() const {
  check_positive("subsoiler.shank_thickness_m", shank_thickness_m);
  check_positive("subsoiler.shank_length_m", shank_length_m);
  check_positive("subsoiler.shank_height_m", shank_height_m);
  check_positive("subsoiler.wing_span_m", wing_span_m);
  check_positive("subsoiler.wing_length_m", wing_length_m);
  check_positive("subsoiler.wing_thickness_m", wing_thickness_m);
  if (!(wing_thickness_m < shank_height_m))
    throw_out_of_range("subsoiler.wing_thickness_m", wing_thickness_m, "(0, subsoiler.shank_height_m)");
}

std::vector<Triangle> subsoiler_triangles(const SubsoilerShape& s) {
  s.validate();
  const double t = 0.5 * s.shank_thickness_m, w = 0.5 * s.wing_span_m, lead = 0.005;
  std::vector<Triangle> tool = box_triangles({-s.shank_length_m, -t, 0.0}, {0.0, t, s.shank_height_m});
  const std::vector<Triangle> wing = box_triangles({lead - s.wing_length_m, -w, 0.0}, {lead, w, s.wing_thickness_m});
  tool.insert(tool.end(), wing.begin(), wing.end());
  return tool;
}

void TillageSpec::validate() const {
  check_positive("bin_length_m", bin_length_m);
  check_positive("bin_width_m", bin_width_m);
  check_positive("bin_height_m", bin_height_m);
  sizes.validate();
  check_positive("surface_energy_scale", surface_energy_scale);
  if (!(time_step_fraction > 0.0 && time_step_fraction <= 1.0))
    throw_out_of_range("time_step_fraction", time_step_fraction, {'(', 0, 1, ']'});
  fill_settle.validate("fill_settle");
  if (tool.empty()) subsoiler.validate();
  check_positive("working_depth_m", working_depth_m);
  if (!(working_depth_m < bin_height_m)) throw_out_of_range("working_depth_m", working_depth_m, "(0, bin_height_m)");
  check_positive("speed_m_s", speed_m_s);
  check_positive("travel_m", travel_m);
  if (!(travel_m < bin_length_m)) throw_out_of_range("travel_m", travel_m, "(0, bin_length_m)");
  check_positive("record_interval_s", record_interval_s);
  if (!(stationary_fraction > 0.0 && stationary_fraction <= 1.0))
    throw_out_of_range("stationary_fraction", stationary_fraction, {'(', 0, 1, ']'});
}

// One pull run. The phases report progress as filling 0-0.3, pulling 0.3-1.
TillageResult run_tillage(const TillageSpec& spec, const SoilParameters& params, std::uint64_t seed,
                          const RunControl& control) {
  const auto t0 = std::chrono::steady_clock::now();
  spec.validate();
  params.validate();
  TillageResult res;
  const double r_max = spec.sizes.max_radius_m();
  RainSpec rain;
  rain.region = BoxRegion{{0, 0, 0}, {spec.bin_length_m, spec.bin_width_m, 1.0}};
  rain.sizes = spec.sizes;
  rain.fill_height_m = spec.bin_height_m;
  rain.density_kg_m3 = params.density_kg_m3;
  rain.wall_clearance_m = 0.05 * r_max;
  rain.max_height_m = 20.0 * spec.bin_height_m;
  const RainPacking pack = rain_pack(rain, seed);

  const RigContactSetup contacts = rig_contacts(params, spec.surface_energy_scale, spec.rolling);
  WorldSettings ws;
  ws.models = contacts.models;
  const Material soil = soil_material(params);
  ws.time_step_s = rig_time_step_s(soil, contacts.soil_soil, spec.sizes.min_radius_m(), spec.time_step_fraction);
  ws.threads = spec.threads;
  World world(ws);
  const MaterialId soil_id = world.add_material(soil);
  const MaterialId steel = world.add_material(steel_65mn());
  world.set_pair_properties(soil_id, soil_id, contacts.soil_soil);
  world.set_pair_properties(soil_id, steel, contacts.soil_steel);
  const double top = pack.column_top_m + 2.0 * r_max;
  world.add_open_box("bin", {0, 0, 0}, {spec.bin_length_m, spec.bin_width_m, top}, steel);
  std::vector<ParticleId> ids;
  for (std::size_t i = 0; i < pack.positions_m.size(); ++i)
    ids.push_back(world.add_sphere({pack.positions_m[i], pack.radii_m[i], soil_id}));
  // the tool waits above the column, behind the rear wall (its tip is its reference point)
  std::vector<Triangle> tool = spec.tool.empty() ? subsoiler_triangles(spec.subsoiler) : spec.tool;
  double lead_x = -kInf;
  for (const Triangle& t : tool) lead_x = std::max({lead_x, t.a.x, t.b.x, t.c.x});
  const Vec3 parked{-lead_x - 2.0 * r_max, 0.5 * spec.bin_width_m, top + 0.05};
  for (Triangle& t : tool) t = {t.a + parked, t.b + parked, t.c + parked};
  const MeshId mesh = world.add_mesh("tool", tool, steel, {}, parked);
  world.initialize();
  res.particles = ids.size();
  res.time_step_s = world.time_step_s();

  const SettleOutcome fill =
      settle(world, ids, after_rain(spec.fill_settle, pack.column_top_m), control, "filling", 0.0, 0.3);
  if (fill.cancelled || fill.failed) {
    res.cancelled = fill.cancelled;
    res.error = fill.cancelled ? "cancelled" : world.error()->message;
    return res;
  }
  if (!fill.settled) res.warnings.push_back("the fill did not settle within fill_settle.max_time_s");
  control.phase_done("filling", world);
  res.surface_z_m = settled_surface_z(world, ids, spec);
  // the furrow strip: passed by the whole tool (its tail is the rearmost vertex) by the end
  double tail_x = kInf;
  for (const Triangle& t : tool) tail_x = std::min({tail_x, t.a.x, t.b.x, t.c.x});
  FurrowProfile& furrow = res.furrow;
  furrow.x_from_m = 4.0 * r_max;  // two diameters clear of the rear wall
  furrow.x_to_m = tail_x + spec.travel_m - 4.0 * r_max;
  const bool furrow_ok = furrow.x_to_m > furrow.x_from_m + 4.0 * r_max;
  if (furrow_ok) furrow.before_z_m = surface_across(world, ids, spec, furrow.x_from_m, furrow.x_to_m);
  else res.warnings.push_back("travel_m too short for a furrow profile behind the tool");
  double mass = 0.0;
  for (const ParticleId id : ids) mass += world.mass_kg(id);
  res.bulk_density_kg_m3 = mass / (spec.bin_length_m * spec.bin_width_m * res.surface_z_m);

  // down to the working depth in one step (nothing is behind the rear wall), then the pull
  const double dt = world.time_step_s();
  const Vec3 start{parked.x, parked.y, res.surface_z_m - spec.working_depth_m};
  world.set_mesh_motion(mesh, {(start - world.mesh_position_m(mesh)) * (1.0 / dt), {}});
  if (!world.step()) {
    res.error = world.error()->message;
    return res;
  }
  world.set_mesh_motion(mesh, {{spec.speed_m_s, 0, 0}, {}});
  const auto steps = static_cast<std::uint64_t>(std::llround(spec.travel_m / spec.speed_m_s / dt));
  const auto per_sample = std::max<std::uint64_t>(1, std::llround(spec.record_interval_s / dt));
  Vec3 sum{};
  for (std::uint64_t k = 1; k <= steps; ++k) {
    if (control.cancelled()) {
      res.cancelled = true;
      res.error = "cancelled";
      return res;
    }
    if (!world.step()) {
      res.error = world.error()->message;
      return res;
    }
    control.stepped("pulling", world);
    sum += world.mesh_force_N(mesh);
    if (k % per_sample != 0) continue;
    const Vec3 f = sum * (1.0 / static_cast<double>(per_sample));
    sum = {};
    const double t = static_cast<double>(k) * dt;
    res.series.push_back({t, t * spec.speed_m_s, -f.x, f.z, f.y});
    control.report("pulling", 0.3 + 0.7 * static_cast<double>(k) / static_cast<double>(steps));
  }
  control.phase_done("pulling", world);
  stationary_statistics(spec, res);
  if (furrow_ok) {
    furrow.after_z_m = surface_across(world, ids, spec, furrow.x_from_m, furrow.x_to_m);
    const double dy = spec.bin_width_m / static_cast<double>(furrow.after_z_m.size());
    for (std::size_t k = 0; k < furrow.after_z_m.size(); ++k) furrow.y_m.push_back((static_cast<double>(k) + 0.5) * dy);
  }
  res.steps = world.steps();
  res.ok = true;
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace soilcal::core
