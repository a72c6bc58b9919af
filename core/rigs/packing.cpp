#include "core/rigs/packing.hpp"

#include "core/range_error.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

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
  const double u1 = uniform01(rng), u2 = 2.0 * std::numbers::pi * uniform01(rng),
               u3 = 2.0 * std::numbers::pi * uniform01(rng);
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
    if (deficit > best_deficit) {
      best_deficit = deficit;
      best = s;
    }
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
    throw std::invalid_argument("sizes.weights has " + std::to_string(weights.size()) + " entries; sizes.radii_m has " +
                                std::to_string(radii_m.size()));
  double sum = 0.0;
  for (std::size_t i = 0; i < radii_m.size(); ++i) {
    if (!(radii_m[i] > 0.0 && radii_m[i] < 1.0))
      fail("sizes.radii_m[" + std::to_string(i) + "]", radii_m[i], "(0, 1) m");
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

namespace {

void validate_rain(const RainSpec& s) {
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
}

// The region's cross-section: centre, half extents, bottom and area.
struct CrossSection {
  double cx = 0, cy = 0, hx = 0, hy = 0, z0 = 0, area_m2 = 0;
  bool disk = false;
};

CrossSection cross_section(const RainSpec& s, double r_max) {
  CrossSection x;
  if (const auto* c = std::get_if<CylinderRegion>(&s.region)) {
    if (!(c->radius_m > 2.0 * r_max + s.wall_clearance_m))
      fail("rain.region.radius_m", c->radius_m,
           "(2 r_max + clearance, inf) = (" + format_number(2 * r_max + s.wall_clearance_m) + ", inf)");
    x.disk = true;
    x.cx = c->center_x_m;
    x.cy = c->center_y_m;
    x.hx = x.hy = c->radius_m;
    x.z0 = c->z_bottom_m;
    x.area_m2 = std::numbers::pi * c->radius_m * c->radius_m;
    return x;
  }
  const auto& b = std::get<BoxRegion>(s.region);
  x.hx = 0.5 * (b.hi_m.x - b.lo_m.x);
  x.hy = 0.5 * (b.hi_m.y - b.lo_m.y);
  if (!(x.hx > r_max + s.wall_clearance_m))
    fail("rain.region.hi_m.x - lo_m.x", 2 * x.hx, "(2 r_max + 2 clearance, inf)");
  if (!(x.hy > r_max + s.wall_clearance_m))
    fail("rain.region.hi_m.y - lo_m.y", 2 * x.hy, "(2 r_max + 2 clearance, inf)");
  x.cx = 0.5 * (b.lo_m.x + b.hi_m.x);
  x.cy = 0.5 * (b.lo_m.y + b.hi_m.y);
  x.z0 = b.lo_m.z;
  x.area_m2 = 4.0 * x.hx * x.hy;
  return x;
}

// What to rain: a body count, or (count 0) a mass.
struct RainTarget {
  std::size_t count = 0;
  double mass_kg = 0.0;
};

RainTarget rain_target(const RainSpec& s, double area_m2) {
  RainTarget t;
  if (s.particle_count) {
    t.count = *s.particle_count;
    if (t.count == 0 || t.count > 50'000'000) fail("rain.particle_count", static_cast<double>(t.count), "[1, 5e7]");
  } else if (s.mass_kg) {
    if (!(*s.mass_kg > 0.0)) fail("rain.mass_kg", *s.mass_kg, "(0, inf)");
    t.mass_kg = *s.mass_kg;
  } else {
    if (!(s.fill_height_m > 0.0)) fail("rain.fill_height_m", s.fill_height_m, "(0, inf)");
    const double particle_volume = 4.0 / 3.0 * std::numbers::pi * s.sizes.mean_cubed_radius_m3();
    const double n = area_m2 * s.fill_height_m * s.solid_fraction_estimate / particle_volume;
    t.count = static_cast<std::size_t>(std::llround(std::max(1.0, n)));
  }
  return t;
}

// The rain, layer by layer: bodies drawn from the distribution and the shape quota, placed at
// random in the layer's cross-section where their bounding circle keeps `gap` from every other
// circle of the layer (found on a grid of cells one bounding diameter b_max wide).
class Rainfall {
 public:
  Rainfall(const RainSpec& s, const CrossSection& x, double r_max, std::uint64_t seed)
      : s_(s), x_(x), cum_(cumulative_number_fractions(s.sizes)), rng_(seed), cell_(2.0 * r_max), gap_(1e-3 * r_max) {
    nx_ = std::max(1, static_cast<int>(std::ceil(2.0 * x.hx / cell_)));
    ny_ = std::max(1, static_cast<int>(std::ceil(2.0 * x.hy / cell_)));
    grid_.resize(static_cast<std::size_t>(nx_) * ny_);
    draw_body();
  }

  [[nodiscard]] double gap_m() const { return gap_; }
  RainPacking& packing() { return out_; }
  void start_layer() {
    for (auto& g : grid_) g.clear();
  }
  // Places the drawn body at height z (up to tries_per_particle tries) and draws the next one;
  // false if it found no room (the body is kept for the next layer).
  bool place_at(double z) {
    constexpr int tries_per_particle = 300;
    for (int t = 0; t < tries_per_particle; ++t) {
      const double lim_x = x_.hx - bound_ - s_.wall_clearance_m, lim_y = x_.hy - bound_ - s_.wall_clearance_m;
      const double x = x_.cx + (2.0 * uniform01(rng_) - 1.0) * lim_x;
      const double y = x_.cy + (2.0 * uniform01(rng_) - 1.0) * lim_y;
      if (x_.disk) {
        const double lim = x_.hx - bound_ - s_.wall_clearance_m;
        if ((x - x_.cx) * (x - x_.cx) + (y - x_.cy) * (y - x_.cy) > lim * lim) continue;
      }
      const auto [ix, iy] = cell_of(x, y);
      if (!free(ix, iy, x, y)) continue;
      grid_[static_cast<std::size_t>(iy) * nx_ + ix].push_back(static_cast<std::uint32_t>(out_.positions_m.size()));
      out_.positions_m.push_back({x, y, z});
      out_.radii_m.push_back(radius_);
      out_.shapes.push_back(shape_);
      out_.orientations.push_back(orientation_);
      out_.bounding_radii_m.push_back(bound_);
      out_.mass_kg += s_.density_kg_m3 * body_volume_m3(shape_, radius_);
      placed_[static_cast<std::size_t>(shape_)] += s_.shapes.by_mass ? radius_ * radius_ * radius_ : 1.0;
      draw_body();
      return true;
    }
    return false;
  }
  [[noreturn]] void fail_no_fit() const {
    throw std::invalid_argument("rain: no particle of radius " + format_number(radius_) + " m (" +
                                std::string(soil_shape_name(shape_)) + ", bounding radius " + format_number(bound_) +
                                " m) fits the region's cross-section");
  }

 private:
  void draw_body() {
    radius_ = draw_radius(s_.sizes, cum_, rng_);
    shape_ = choose_shape(s_.shapes, placed_, s_.shapes.by_mass ? radius_ * radius_ * radius_ : 1.0);
    bound_ = shape_ == SoilShape::sphere ? radius_ : radius_ * soil_shape_info(shape_).bounding_radius_m;
    orientation_ = shape_ == SoilShape::sphere ? Quaternion{} : random_rotation(rng_);
  }
  [[nodiscard]] std::pair<int, int> cell_of(double x, double y) const {
    const int ix = std::clamp(static_cast<int>((x - (x_.cx - x_.hx)) / cell_), 0, nx_ - 1);
    const int iy = std::clamp(static_cast<int>((y - (x_.cy - x_.hy)) / cell_), 0, ny_ - 1);
    return {ix, iy};
  }
  [[nodiscard]] bool free(int ix, int iy, double x, double y) const {
    for (int jy = std::max(0, iy - 1); jy <= std::min(ny_ - 1, iy + 1); ++jy)
      for (int jx = std::max(0, ix - 1); jx <= std::min(nx_ - 1, ix + 1); ++jx)
        for (std::uint32_t k : grid_[static_cast<std::size_t>(jy) * nx_ + jx]) {
          const Vec3& q = out_.positions_m[k];
          const double rr = bound_ + out_.bounding_radii_m[k] + gap_;
          if ((q.x - x) * (q.x - x) + (q.y - y) * (q.y - y) < rr * rr) return false;
        }
    return true;
  }

  const RainSpec& s_;
  const CrossSection x_;
  const std::vector<double> cum_;
  std::mt19937_64 rng_;
  const double cell_, gap_;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<std::uint32_t>> grid_;
  RainPacking out_;
  std::array<double, 3> placed_{};  // count or mass per shape, for the quota rule
  double radius_ = 0.0, bound_ = 0.0;
  SoilShape shape_ = SoilShape::sphere;
  Quaternion orientation_{};
};

// Bodies per layer: layer_area_fraction of the cross-section in mean bounding circles.
std::size_t bodies_per_layer(const RainSpec& s, double area_m2) {
  const std::vector<double> cum = cumulative_number_fractions(s.sizes);
  double mean_r2 = 0.0, prev = 0.0;
  for (std::size_t i = 0; i < cum.size(); ++i) {
    mean_r2 += (cum[i] - prev) * s.sizes.radii_m[i] * s.sizes.radii_m[i];
    prev = cum[i];
  }
  const double mean_b2 = mean_r2 * mean_squared_bounding_factor(s.shapes);  // bounding circles
  return static_cast<std::size_t>(std::max(1.0, s.layer_area_fraction * area_m2 / (std::numbers::pi * mean_b2)));
}

}  // namespace

RainPacking rain_pack(const RainSpec& s, std::uint64_t seed) {
  validate_rain(s);
  // the rain works with bounding spheres: b_max is r_max for spheres
  const double r_max = largest_bounding_radius_m(s.sizes, s.shapes);
  const CrossSection x = cross_section(s, r_max);
  const RainTarget target = rain_target(s, x.area_m2);
  const double pitch = 2.0 * r_max * (1.0 + s.layer_gap_fraction);
  const std::size_t per_layer = bodies_per_layer(s, x.area_m2);
  Rainfall rain(s, x, r_max, seed);
  RainPacking& out = rain.packing();
  auto done = [&] { return target.count ? out.positions_m.size() >= target.count : out.mass_kg >= target.mass_kg; };
  for (std::size_t layer = 0; !done(); ++layer) {
    const double z = x.z0 + s.wall_clearance_m + r_max + rain.gap_m() + static_cast<double>(layer) * pitch;
    if (z + r_max > s.max_height_m)
      throw std::invalid_argument("rain: the column would reach z = " + format_number(z + r_max) +
                                  " m, above rain.max_height_m = " + format_number(s.max_height_m) +
                                  " (raise layer_area_fraction or the height, or lower the target)");
    rain.start_layer();
    const std::size_t first = out.positions_m.size();
    for (std::size_t in_layer = 0; in_layer < per_layer && !done(); ++in_layer)
      if (!rain.place_at(z)) break;  // layer full for this body: keep it for the next layer
    if (out.positions_m.size() == first) rain.fail_no_fit();
    out.layers = layer + 1;
    out.column_top_m = z + r_max;
  }
  return std::move(out);
}

SettleCriterion after_rain(SettleCriterion fill, double column_top_m) {
  fill.min_time_s = std::max(fill.min_time_s, std::sqrt(2.0 * column_top_m / 9.81));
  fill.max_time_s = std::max(fill.max_time_s, fill.min_time_s);
  return fill;
}

void SettleCriterion::validate(std::string_view name) const {
  const std::string n(name);
  if (!(ke_per_particle_J > 0.0) || !std::isfinite(ke_per_particle_J))
    fail(n + ".ke_per_particle_J", ke_per_particle_J, "(0, inf)");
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
  const auto check_steps =
      std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(c.check_interval_s / dt)));
  const auto max_steps = static_cast<std::uint64_t>(std::llround(c.max_time_s / dt));
  const auto min_steps = static_cast<std::uint64_t>(std::llround(c.min_time_s / dt));
  control.report(phase, f0);
  for (std::uint64_t k = 1; k <= max_steps; ++k) {
    if (control.cancelled()) {
      o.cancelled = true;
      break;
    }
    if (!w.step()) {
      o.failed = true;
      break;
    }
    control.stepped(phase, w);
    if (k % check_steps == 0) {
      o.ke_per_particle_J = kinetic_energy_per_particle_J(w, ids);
      control.report(
          phase, f0 + (f1 - f0) * static_cast<double>(k) / static_cast<double>(std::max<std::uint64_t>(1, max_steps)));
      if (k >= min_steps && o.ke_per_particle_J < c.ke_per_particle_J) {
        o.settled = true;
        o.time_s = static_cast<double>(k) * dt;
        break;
      }
    }
    o.time_s = static_cast<double>(k) * dt;
  }
  if (!o.settled && !o.failed && !o.cancelled) o.ke_per_particle_J = kinetic_energy_per_particle_J(w, ids);
  return o;
}

}  // namespace soilcal::core
