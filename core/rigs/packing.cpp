#include "core/rigs/packing.hpp"

#include "core/range_error.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

namespace soilcal::core {
namespace {

[[noreturn]] void fail(const std::string& field, double v, const std::string& range) {
  throw_out_of_range(field, v, range);
}

// Number fractions, cumulative, from the distribution's weights.
std::vector<double> cumulative_number_fractions(const SizeDistribution& d) {
  std::vector<double> c(d.radii_m.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const double r = d.radii_m[i];
    sum += d.mass_weights ? d.weights[i] / (r * r * r) : d.weights[i];
    c[i] = sum;
  }
  for (double& x : c) x /= sum;
  return c;
}

double draw_radius(const SizeDistribution& d, const std::vector<double>& cum, std::mt19937_64& rng) {
  const double u = uniform01(rng);
  for (std::size_t i = 0; i < cum.size(); ++i)
    if (u < cum[i]) return d.radii_m[i];
  return d.radii_m.back();
}

// Uniformly random rotation (Shoemake 1992, "Uniform random rotations", Graphics Gems III).
Quaternion random_rotation(std::mt19937_64& rng) {
  const double u1 = uniform01(rng), u2 = 2.0 * std::numbers::pi * uniform01(rng), u3 = 2.0 * std::numbers::pi * uniform01(rng);
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  return normalized(Quaternion{b * std::cos(u3), a * std::sin(u2), a * std::cos(u2), b * std::sin(u3)});
}

// Quota rule: the shape whose share after adding a body of weight w falls furthest below its
// target fraction (ties: the first in sphere, ellipsoid, cone order).
SoilShape choose_shape(const ShapeMix& mix, const std::array<double, 3>& placed, double w) {
  if (mix.spheres_only()) return SoilShape::sphere;
  const double total = placed[0] + placed[1] + placed[2] + w;
  SoilShape best = SoilShape::sphere;
  double best_deficit = -1e300;
  for (SoilShape s : all_soil_shapes) {
    const double f = mix.fraction(s);
    if (!(f > 0.0)) continue;
    const double deficit = f * total - placed[static_cast<std::size_t>(s)];
    if (deficit > best_deficit) { best_deficit = deficit; best = s; }
  }
  return best;
}

// Mean squared bounding factor of the mix (number fractions; equal for both bases in
// expectation, since a shape's volume does not depend on it).
double mean_squared_bounding_factor(const ShapeMix& mix) {
  if (mix.spheres_only()) return 1.0;
  double m = 0.0;
  for (SoilShape s : all_soil_shapes) {
    const double b = soil_shape_info(s).bounding_radius_m;
    m += mix.fraction(s) * b * b;
  }
  return m;
}

// Volume of a body of size r: exact for a sphere, the template's union volume for a clump (the
// engine's own mass).
double body_volume_m3(SoilShape s, double r) {
  if (s == SoilShape::sphere) return 4.0 / 3.0 * std::numbers::pi * r * r * r;
  return soil_shape_info(s).volume_m3 * r * r * r;
}

}  // namespace

void SizeDistribution::validate() const {
  if (radii_m.empty()) throw std::invalid_argument("sizes.radii_m is empty (need at least one radius)");
  if (weights.size() != radii_m.size())
    throw std::invalid_argument("sizes.weights has " + std::to_string(weights.size()) +
                                " entries; sizes.radii_m has " + std::to_string(radii_m.size()));
  double sum = 0.0;
  for (std::size_t i = 0; i < radii_m.size(); ++i) {
    if (!(radii_m[i] > 0.0 && radii_m[i] < 1.0)) fail("sizes.radii_m[" + std::to_string(i) + "]", radii_m[i], "(0, 1) m");
    if (!(weights[i] >= 0.0) || !std::isfinite(weights[i]))
      fail("sizes.weights[" + std::to_string(i) + "]", weights[i], "[0, inf)");
    sum += weights[i];
  }
  if (!(sum > 0.0)) throw std::invalid_argument("sizes.weights sum to 0 (need a positive weight)");
}

double SizeDistribution::max_radius_m() const { return *std::max_element(radii_m.begin(), radii_m.end()); }
double SizeDistribution::min_radius_m() const { return *std::min_element(radii_m.begin(), radii_m.end()); }

double SizeDistribution::mean_cubed_radius_m3() const {
  const std::vector<double> cum = cumulative_number_fractions(*this);
  double m = 0.0, prev = 0.0;
  for (std::size_t i = 0; i < cum.size(); ++i) {
    m += (cum[i] - prev) * radii_m[i] * radii_m[i] * radii_m[i];
    prev = cum[i];
  }
  return m;
}

double smallest_sphere_radius_m(const SizeDistribution& sizes, const ShapeMix& shapes) {
  return sizes.min_radius_m() * shapes.min_sphere_factor();
}

double largest_bounding_radius_m(const SizeDistribution& sizes, const ShapeMix& shapes) {
  return sizes.max_radius_m() * shapes.max_bounding_factor();
}

RainPacking rain_pack(const RainSpec& s, std::uint64_t seed) {
  s.sizes.validate();
  s.shapes.validate("rain.shapes");
  if (!(s.layer_area_fraction > 0.0 && s.layer_area_fraction <= 0.54))
    fail("rain.layer_area_fraction", s.layer_area_fraction, "(0, 0.54]");
  if (!(s.solid_fraction_estimate > 0.05 && s.solid_fraction_estimate <= 0.74))
    fail("rain.solid_fraction_estimate", s.solid_fraction_estimate, "(0.05, 0.74]");
  if (!(s.wall_clearance_m >= 0.0)) fail("rain.wall_clearance_m", s.wall_clearance_m, "[0, inf)");
  if (!(s.layer_gap_fraction >= 0.0 && s.layer_gap_fraction <= 10.0))
    fail("rain.layer_gap_fraction", s.layer_gap_fraction, "[0, 10]");
  if (!(s.density_kg_m3 > 0.0)) fail("rain.density_kg_m3", s.density_kg_m3, "(0, inf)");

  // the rain works with bounding spheres: b_max is r_max for spheres
  const double r_max = largest_bounding_radius_m(s.sizes, s.shapes);
  // cross-section: centre, half extents and area
  double cx = 0, cy = 0, hx = 0, hy = 0, z0 = 0, area = 0;
  bool disk = false;
  if (const auto* c = std::get_if<CylinderRegion>(&s.region)) {
    if (!(c->radius_m > 2.0 * r_max + s.wall_clearance_m))
      fail("rain.region.radius_m", c->radius_m, "(2 r_max + clearance, inf) = (" + format_number(2 * r_max + s.wall_clearance_m) + ", inf)");
    disk = true;
    cx = c->center_x_m; cy = c->center_y_m; hx = hy = c->radius_m; z0 = c->z_bottom_m;
    area = std::numbers::pi * c->radius_m * c->radius_m;
  } else {
    const auto& b = std::get<BoxRegion>(s.region);
    hx = 0.5 * (b.hi_m.x - b.lo_m.x);
    hy = 0.5 * (b.hi_m.y - b.lo_m.y);
    if (!(hx > r_max + s.wall_clearance_m)) fail("rain.region.hi_m.x - lo_m.x", 2 * hx, "(2 r_max + 2 clearance, inf)");
    if (!(hy > r_max + s.wall_clearance_m)) fail("rain.region.hi_m.y - lo_m.y", 2 * hy, "(2 r_max + 2 clearance, inf)");
    cx = 0.5 * (b.lo_m.x + b.hi_m.x); cy = 0.5 * (b.lo_m.y + b.hi_m.y); z0 = b.lo_m.z;
    area = 4.0 * hx * hy;
  }

  // target
  const double mean_r3 = s.sizes.mean_cubed_radius_m3();
  const double particle_volume = 4.0 / 3.0 * std::numbers::pi * mean_r3;
  std::size_t target_count = 0;
  double target_mass = 0.0;
  if (s.particle_count) {
    target_count = *s.particle_count;
    if (target_count == 0 || target_count > 50'000'000)
      fail("rain.particle_count", static_cast<double>(target_count), "[1, 5e7]");
  } else if (s.mass_kg) {
    if (!(*s.mass_kg > 0.0)) fail("rain.mass_kg", *s.mass_kg, "(0, inf)");
    target_mass = *s.mass_kg;
  } else {
    if (!(s.fill_height_m > 0.0)) fail("rain.fill_height_m", s.fill_height_m, "(0, inf)");
    const double n = area * s.fill_height_m * s.solid_fraction_estimate / particle_volume;
    target_count = static_cast<std::size_t>(std::llround(std::max(1.0, n)));
  }

  std::mt19937_64 rng(seed);
  const std::vector<double> cum = cumulative_number_fractions(s.sizes);
  RainPacking out;
  const double pitch = 2.0 * r_max * (1.0 + s.layer_gap_fraction);
  const double cell = 2.0 * r_max;
  const int nx = std::max(1, static_cast<int>(std::ceil(2.0 * hx / cell)));
  const int ny = std::max(1, static_cast<int>(std::ceil(2.0 * hy / cell)));
  std::vector<std::vector<std::uint32_t>> grid(static_cast<std::size_t>(nx) * ny);
  auto cell_of = [&](double x, double y) {
    const int ix = std::clamp(static_cast<int>((x - (cx - hx)) / cell), 0, nx - 1);
    const int iy = std::clamp(static_cast<int>((y - (cy - hy)) / cell), 0, ny - 1);
    return std::pair<int, int>{ix, iy};
  };
  const double mean_r2 = [&] {
    double m = 0.0, prev = 0.0;
    for (std::size_t i = 0; i < cum.size(); ++i) { m += (cum[i] - prev) * s.sizes.radii_m[i] * s.sizes.radii_m[i]; prev = cum[i]; }
    return m;
  }();
  const double mean_b2 = mean_r2 * mean_squared_bounding_factor(s.shapes);  // bounding circles
  const auto per_layer = static_cast<std::size_t>(std::max(1.0, s.layer_area_fraction * area / (std::numbers::pi * mean_b2)));
  constexpr int tries_per_particle = 300;
  const double gap = 1e-3 * r_max;  // keeps neighbours strictly apart

  auto done = [&] {
    return target_count ? out.positions_m.size() >= target_count : out.mass_kg >= target_mass;
  };
  std::array<double, 3> placed{};  // count or mass per shape, for the quota rule
  double radius = 0.0, bound = 0.0;
  SoilShape shape = SoilShape::sphere;
  Quaternion orientation{};
  auto draw_body = [&] {
    radius = draw_radius(s.sizes, cum, rng);
    shape = choose_shape(s.shapes, placed, s.shapes.by_mass ? radius * radius * radius : 1.0);
    bound = shape == SoilShape::sphere ? radius : radius * soil_shape_info(shape).bounding_radius_m;
    orientation = shape == SoilShape::sphere ? Quaternion{} : random_rotation(rng);
  };
  draw_body();
  for (std::size_t layer = 0; !done(); ++layer) {
    const double z = z0 + s.wall_clearance_m + r_max + gap + static_cast<double>(layer) * pitch;
    if (z + r_max > s.max_height_m)
      throw std::invalid_argument("rain: the column would reach z = " + format_number(z + r_max) + " m, above rain.max_height_m = " +
                                  format_number(s.max_height_m) + " (raise layer_area_fraction or the height, or lower the target)");
    for (auto& g : grid) g.clear();
    const std::size_t first = out.positions_m.size();
    std::size_t in_layer = 0;
    while (in_layer < per_layer && !done()) {
      bool ok = false;
      for (int t = 0; t < tries_per_particle && !ok; ++t) {
        const double lim_x = hx - bound - s.wall_clearance_m, lim_y = hy - bound - s.wall_clearance_m;
        const double x = cx + (2.0 * uniform01(rng) - 1.0) * lim_x;
        const double y = cy + (2.0 * uniform01(rng) - 1.0) * lim_y;
        if (disk) {
          const double lim = hx - bound - s.wall_clearance_m;
          if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > lim * lim) continue;
        }
        const auto [ix, iy] = cell_of(x, y);
        bool free = true;
        for (int jy = std::max(0, iy - 1); jy <= std::min(ny - 1, iy + 1) && free; ++jy)
          for (int jx = std::max(0, ix - 1); jx <= std::min(nx - 1, ix + 1) && free; ++jx)
            for (std::uint32_t k : grid[static_cast<std::size_t>(jy) * nx + jx]) {
              const Vec3& q = out.positions_m[k];
              const double rr = bound + out.bounding_radii_m[k] + gap;
              if ((q.x - x) * (q.x - x) + (q.y - y) * (q.y - y) < rr * rr) { free = false; break; }
            }
        if (!free) continue;
        grid[static_cast<std::size_t>(iy) * nx + ix].push_back(static_cast<std::uint32_t>(out.positions_m.size()));
        out.positions_m.push_back({x, y, z});
        out.radii_m.push_back(radius);
        out.shapes.push_back(shape);
        out.orientations.push_back(orientation);
        out.bounding_radii_m.push_back(bound);
        out.mass_kg += s.density_kg_m3 * body_volume_m3(shape, radius);
        placed[static_cast<std::size_t>(shape)] += s.shapes.by_mass ? radius * radius * radius : 1.0;
        ok = true;
      }
      if (!ok) break;  // layer full for this body: keep it for the next layer
      ++in_layer;
      draw_body();
    }
    if (out.positions_m.size() == first)
      throw std::invalid_argument("rain: no particle of radius " + format_number(radius) + " m (" +
                                  std::string(soil_shape_name(shape)) + ", bounding radius " + format_number(bound) +
                                  " m) fits the region's cross-section");
    out.layers = layer + 1;
    out.column_top_m = z + r_max;
  }
  return out;
}

void SettleCriterion::validate(std::string_view name) const {
  const std::string n(name);
  if (!(ke_per_particle_J > 0.0) || !std::isfinite(ke_per_particle_J)) fail(n + ".ke_per_particle_J", ke_per_particle_J, "(0, inf)");
  if (!(min_time_s >= 0.0)) fail(n + ".min_time_s", min_time_s, "[0, max_time_s]");
  if (!(max_time_s >= min_time_s && max_time_s <= 1e4)) fail(n + ".max_time_s", max_time_s, "[min_time_s, 1e4]");
  if (!(check_interval_s > 0.0 && check_interval_s <= max_time_s + 1e-12))
    fail(n + ".check_interval_s", check_interval_s, "(0, max_time_s]");
}

double kinetic_energy_per_particle_J(const World& w, const std::vector<ParticleId>& ids) {
  if (ids.empty()) return 0.0;
  double e = 0.0;
  for (ParticleId id : ids) e += 0.5 * w.mass_kg(id) * norm_squared(w.velocity_m_s(id));
  return e / static_cast<double>(ids.size());
}

double rotational_energy_per_particle_J(const World& w, const std::vector<ParticleId>& ids) {
  if (ids.empty()) return 0.0;
  double e = 0.0;
  for (ParticleId id : ids) {
    const double r = w.radius_m(id);
    e += 0.2 * w.mass_kg(id) * r * r * norm_squared(w.angular_velocity_rad_s(id));  // I = 2/5 m r^2
  }
  return e / static_cast<double>(ids.size());
}

double kinetic_energy_per_particle_J(const World& w, const BodySet& b) {
  if (b.size() == 0) return 0.0;
  double e = 0.0;
  for (ParticleId id : b.spheres) e += 0.5 * w.mass_kg(id) * norm_squared(w.velocity_m_s(id));
  for (ClumpId c : b.clumps) e += 0.5 * w.clump_mass_kg(c) * norm_squared(w.clump_velocity_m_s(c));
  return e / static_cast<double>(b.size());
}

double rotational_energy_per_particle_J(const World& w, const BodySet& b) {
  if (b.size() == 0) return 0.0;
  double e = 0.0;
  for (ParticleId id : b.spheres) {
    const double r = w.radius_m(id);
    e += 0.2 * w.mass_kg(id) * r * r * norm_squared(w.angular_velocity_rad_s(id));  // I = 2/5 m r^2
  }
  for (ClumpId c : b.clumps) e += 0.5 * dot(w.clump_angular_momentum(c), w.clump_angular_velocity_rad_s(c));
  return e / static_cast<double>(b.size());
}

SettleOutcome settle(World& w, const std::vector<ParticleId>& ids, const SettleCriterion& c, const RunControl& control,
                     std::string_view phase, double f0, double f1) {
  return settle(w, BodySet{ids, {}}, c, control, phase, f0, f1);
}

SettleOutcome settle(World& w, const BodySet& ids, const SettleCriterion& c, const RunControl& control,
                     std::string_view phase, double f0, double f1) {
  SettleOutcome o;
  const double dt = w.time_step_s();
  const auto check_steps = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(c.check_interval_s / dt)));
  const auto max_steps = static_cast<std::uint64_t>(std::llround(c.max_time_s / dt));
  const auto min_steps = static_cast<std::uint64_t>(std::llround(c.min_time_s / dt));
  control.report(phase, f0);
  for (std::uint64_t k = 1; k <= max_steps; ++k) {
    if (control.cancelled()) { o.cancelled = true; break; }
    if (!w.step()) { o.failed = true; break; }
    control.stepped(phase, w);
    if (k % check_steps == 0) {
      o.ke_per_particle_J = kinetic_energy_per_particle_J(w, ids);
      control.report(phase, f0 + (f1 - f0) * static_cast<double>(k) / static_cast<double>(std::max<std::uint64_t>(1, max_steps)));
      if (k >= min_steps && o.ke_per_particle_J < c.ke_per_particle_J) { o.settled = true; o.time_s = static_cast<double>(k) * dt; break; }
    }
    o.time_s = static_cast<double>(k) * dt;
  }
  if (!o.settled && !o.failed && !o.cancelled) o.ke_per_particle_J = kinetic_energy_per_particle_J(w, ids);
  return o;
}

}  // namespace soilcal::core
