#include "core/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "core/range_error.hpp"
#include "core/time_step.hpp"

#ifdef _OPENMP
#include <omp.h>
#define SOILCAL_OMP(x) _Pragma(#x)
#else
#define SOILCAL_OMP(x)
#endif

namespace soilcal::core {
namespace {

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument(what); }

constexpr double kInf = std::numeric_limits<double>::infinity();

// Calls f.template operator()<N, R>() for the scene's model combination: the one switch that
// picks the inlined contact pipeline, once per loop.
template <class F>
void dispatch(const ContactModels& m, F&& f) {
  auto with_rolling = [&]<NormalModel N>() {
    switch (m.rolling) {
      case RollingModel::none: f.template operator()<N, RollingModel::none>(); break;
      case RollingModel::constant_torque: f.template operator()<N, RollingModel::constant_torque>(); break;
      case RollingModel::epsd: f.template operator()<N, RollingModel::epsd>(); break;
    }
  };
  if (m.normal == NormalModel::hertz) with_rolling.template operator()<NormalModel::hertz>();
  else with_rolling.template operator()<NormalModel::jkr>();
}

}  // namespace

World::World(WorldSettings settings) : settings_(std::move(settings)) {}

MaterialId World::add_material(const Material& material) {
  if (initialized_) fail("add_material: the world is already initialized");
  const std::size_t n = materials_.size();
  std::vector<std::optional<PairProperties>> grown((n + 1) * (n + 1));
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) grown[a * (n + 1) + b] = pair_props_[a * n + b];
  pair_props_.swap(grown);
  materials_.push_back(material);
  return static_cast<MaterialId>(n);
}

void World::set_pair_properties(MaterialId a, MaterialId b, const PairProperties& properties) {
  const std::size_t n = materials_.size();
  if (a >= n || b >= n) fail("set_pair_properties: material id out of range [0, " + std::to_string(n) + ")");
  pair_props_[a * n + b] = properties;
  pair_props_[b * n + a] = properties;
}

ParticleId World::add_sphere(const SphereSpec& s) {
  if (initialized_) fail("add_sphere: the world is already initialized");
  const auto id = static_cast<ParticleId>(p_.size());
  if (s.material >= materials_.size())
    throw_out_of_range("sphere " + std::to_string(id) + ".material", s.material, {'[', 0, double(materials_.size()), ')'});
  if (!(s.radius_m > 0.0) || !std::isfinite(s.radius_m))
    throw_out_of_range("sphere " + std::to_string(id) + ".radius_m", s.radius_m, {'(', 0, kInf, ')'});
  const double rho = materials_[s.material].density_kg_m3;
  const double m = rho * 4.0 / 3.0 * std::numbers::pi * s.radius_m * s.radius_m * s.radius_m;
  const double inertia = 0.4 * m * s.radius_m * s.radius_m;  // solid sphere
  return push_sphere(s, m, inertia, !s.fixed, Particles::kNoBody);
}

ParticleId World::push_sphere(const SphereSpec& s, double m, double inertia, bool integrated,
                              std::uint32_t body) {
  const auto id = static_cast<ParticleId>(p_.size());
  const bool member = body != Particles::kNoBody;
  p_.position_m.push_back(s.position_m);
  p_.velocity_m_s.push_back(s.velocity_m_s);
  p_.omega_rad_s.push_back(s.angular_velocity_rad_s);
  p_.force_N.push_back({});
  p_.torque_Nm.push_back({});
  p_.radius_m.push_back(s.radius_m);
  p_.mass_kg.push_back(m);
  p_.inv_mass.push_back(integrated || member ? 1.0 / m : 0.0);
  p_.inertia_kg_m2.push_back(inertia);
  p_.inv_inertia.push_back(integrated && !member ? 1.0 / inertia : 0.0);
  p_.gravity_mass_kg.push_back(integrated && !member ? m : 0.0);
  p_.rolling_magnitude_Nm.push_back(0.0);
  p_.material.push_back(s.material);
  p_.id.push_back(id);
  p_.body.push_back(body);
  slot_.push_back(id);
  return id;
}

TemplateId World::add_clump_template(const ClumpTemplate& shape) {
  if (initialized_) fail("add_clump_template: the world is already initialized");
  templates_.push_back({shape, union_mass_properties(shape.spheres)});
  return static_cast<TemplateId>(templates_.size() - 1);
}

ClumpId World::add_clump(const ClumpSpec& spec) {
  if (initialized_) fail("add_clump: the world is already initialized");
  const auto cid = static_cast<ClumpId>(clumps_.size());
  const std::string who = "clump " + std::to_string(cid);
  if (spec.shape >= templates_.size())
    throw_out_of_range(who + ".shape", spec.shape, {'[', 0, double(templates_.size()), ')'});
  if (spec.material >= materials_.size())
    throw_out_of_range(who + ".material", spec.material, {'[', 0, double(materials_.size()), ')'});
  if (!(spec.scale > 0.0) || !std::isfinite(spec.scale))
    throw_out_of_range(who + ".scale", spec.scale, {'(', 0, kInf, ')'});
  const TemplateData& t = templates_[spec.shape];
  const double rho = materials_[spec.material].density_kg_m3;
  const double sc = spec.scale, s5 = sc * sc * sc * sc * sc;
  Clump c;
  c.mass_kg = rho * t.mass.volume_m3 * sc * sc * sc;  // the union's volume, not the spheres' sum
  c.inertia_kg_m2 = {rho * t.mass.principal_m5[0] * s5, rho * t.mass.principal_m5[1] * s5,
                     rho * t.mass.principal_m5[2] * s5};
  c.orientation = normalized(normalized(spec.orientation) * t.mass.principal_axes);
  c.position_m = spec.position_m;
  c.velocity_m_s = spec.velocity_m_s;
  const Vec3 w_body = rotate_inverse(c.orientation, spec.angular_velocity_rad_s);
  c.angular_momentum = rotate(c.orientation, Vec3{c.inertia_kg_m2.x * w_body.x, c.inertia_kg_m2.y * w_body.y,
                                                  c.inertia_kg_m2.z * w_body.z});
  for (const SphereElement& e : t.shape.spheres) {
    const Vec3 off = sc * rotate_inverse(t.mass.principal_axes, e.center_m - t.mass.center_m);
    const Vec3 arm = rotate(c.orientation, off);
    SphereSpec s;
    s.position_m = c.position_m + arm;
    s.radius_m = sc * e.radius_m;
    s.material = spec.material;
    s.velocity_m_s = c.velocity_m_s + cross(spec.angular_velocity_rad_s, arm);
    s.angular_velocity_rad_s = spec.angular_velocity_rad_s;
    c.offsets_m.push_back(off);
    c.members.push_back(push_sphere(s, c.mass_kg, c.inertia_kg_m2.x, true, cid));
  }
  clumps_.push_back(std::move(c));
  return cid;
}

Vec3 World::clump_omega(const Clump& c, const Vec3& angular_momentum) const {
  const Vec3 l = rotate_inverse(c.orientation, angular_momentum);
  return rotate(c.orientation, Vec3{l.x / c.inertia_kg_m2.x, l.y / c.inertia_kg_m2.y, l.z / c.inertia_kg_m2.z});
}

// Force and torque (about the centre of mass) on a clump from its spheres' last evaluation.
World::Load World::clump_load(const Clump& c) const {
  Load l;
  l.force_N = settings_.gravity_m_s2 * c.mass_kg;
  for (const ParticleId id : c.members) {
    const std::uint32_t k = slot_[id];
    l.force_N += p_.force_N[k];
    l.torque_Nm += p_.torque_Nm[k] + rolling_torque(k) + cross(p_.position_m[k] - c.position_m, p_.force_N[k]);
  }
  return l;
}

// Leapfrog for clumps: kick momentum and angular momentum, drift the centre, rotate by the
// symplectic splitting of Dullweber, Leimkuhler & McLachlan (1997): free rotations about the
// principal axes 1 (dt/2), 2 (dt/2), 3 (dt), 2 (dt/2), 1 (dt/2); each rotates the body-frame
// angular momentum and the orientation exactly. Then place the member spheres.
double World::integrate_clumps(const std::vector<Load>& loads, double kick) {
  const double dt = dt_;
  double max_v2 = 0.0;
  for (std::size_t ci = 0; ci < clumps_.size(); ++ci) {
    Clump& c = clumps_[ci];
    c.velocity_m_s += (kick / c.mass_kg) * loads[ci].force_N;
    c.angular_momentum += kick * loads[ci].torque_Nm;
    c.position_m += dt * c.velocity_m_s;
    Vec3 pi = rotate_inverse(c.orientation, c.angular_momentum);
    Quaternion q = c.orientation;
    auto turn = [&](int axis, double h) {
      const double moment = axis == 0 ? c.inertia_kg_m2.x : axis == 1 ? c.inertia_kg_m2.y : c.inertia_kg_m2.z;
      const double comp = axis == 0 ? pi.x : axis == 1 ? pi.y : pi.z;
      const double theta = h * comp / moment;
      const double co = std::cos(theta), si = std::sin(theta);
      const Vec3 e = axis == 0 ? Vec3{1, 0, 0} : axis == 1 ? Vec3{0, 1, 0} : Vec3{0, 0, 1};
      // body-frame momentum turns by -theta about e, the orientation by +theta
      if (axis == 0) pi = {pi.x, co * pi.y + si * pi.z, -si * pi.y + co * pi.z};
      else if (axis == 1) pi = {co * pi.x - si * pi.z, pi.y, si * pi.x + co * pi.z};
      else pi = {co * pi.x + si * pi.y, -si * pi.x + co * pi.y, pi.z};
      q = q * axis_angle(e, theta);
    };
    turn(0, 0.5 * dt);
    turn(1, 0.5 * dt);
    turn(2, dt);
    turn(1, 0.5 * dt);
    turn(0, 0.5 * dt);
    c.orientation = normalized(q);
    const Vec3 w = clump_omega(c, c.angular_momentum);
    for (std::size_t m = 0; m < c.members.size(); ++m) {
      const std::uint32_t k = slot_[c.members[m]];
      const Vec3 arm = rotate(c.orientation, c.offsets_m[m]);
      p_.position_m[k] = c.position_m + arm;
      p_.velocity_m_s[k] = c.velocity_m_s + cross(w, arm);
      p_.omega_rad_s[k] = w;
      max_v2 = std::max(max_v2, norm_squared(p_.velocity_m_s[k]));
    }
  }
  return max_v2;
}

Vec3 World::clump_velocity_m_s(ClumpId id) const {
  const Clump& c = clumps_[id];
  if (synchronized_) return c.velocity_m_s;
  return c.velocity_m_s + (0.5 * dt_ / c.mass_kg) * clump_load(c).force_N;
}

Vec3 World::clump_angular_momentum(ClumpId id) const {
  const Clump& c = clumps_[id];
  if (synchronized_) return c.angular_momentum;
  return c.angular_momentum + (0.5 * dt_) * clump_load(c).torque_Nm;
}

Vec3 World::clump_angular_velocity_rad_s(ClumpId id) const {
  return clump_omega(clumps_[id], clump_angular_momentum(id));
}

WallId World::add_wall(std::string name, WallShape shape, MaterialId material, Vec3 velocity_m_s) {
  if (initialized_) fail("add_wall: the world is already initialized");
  if (material >= materials_.size())
    throw_out_of_range("wall '" + name + "'.material", material, {'[', 0, double(materials_.size()), ')'});
  Wall w;
  w.name = std::move(name);
  w.shape = shape;
  w.material = material;
  w.velocity_m_s = velocity_m_s;
  walls_.push_back(std::move(w));
  return static_cast<WallId>(walls_.size() - 1);
}

WallId World::add_open_box(const std::string& name, Vec3 lo, Vec3 hi, MaterialId material) {
  const Vec3 c = 0.5 * (lo + hi), h = 0.5 * (hi - lo);
  const WallId floor = add_wall(name + ".floor", RectangleWall{{c.x, c.y, lo.z}, {0, 0, 1}, {1, 0, 0}, h.x, h.y}, material);
  add_wall(name + ".-x", RectangleWall{{lo.x, c.y, c.z}, {1, 0, 0}, {0, 1, 0}, h.y, h.z}, material);
  add_wall(name + ".+x", RectangleWall{{hi.x, c.y, c.z}, {-1, 0, 0}, {0, 1, 0}, h.y, h.z}, material);
  add_wall(name + ".-y", RectangleWall{{c.x, lo.y, c.z}, {0, 1, 0}, {0, 0, 1}, h.z, h.x}, material);
  add_wall(name + ".+y", RectangleWall{{c.x, hi.y, c.z}, {0, -1, 0}, {0, 0, 1}, h.z, h.x}, material);
  return floor;
}

void World::set_wall_velocity(WallId wall, Vec3 velocity_m_s) { walls_.at(wall).velocity_m_s = velocity_m_s; }

void World::set_wall_servo(WallId wall, std::optional<ServoControl> servo) {
  walls_.at(wall).servo = servo;
  if (initialized_) validate_servo(walls_[wall]);
}

void World::validate_servo(const Wall& w) const {
  if (!w.servo) return;
  const std::string who = "wall '" + w.name + "'.servo";
  if (std::holds_alternative<CylinderWall>(w.shape)) fail(who + ": only plane and rectangle walls can be servo-controlled");
  if (!(w.servo->target_force_N >= 0.0) || !std::isfinite(w.servo->target_force_N))
    throw_out_of_range(who + ".target_force_N", w.servo->target_force_N, {'[', 0, kInf, ')'});
  if (!(w.servo->gain_m_per_N_s > 0.0) || !std::isfinite(w.servo->gain_m_per_N_s))
    throw_out_of_range(who + ".gain_m_per_N_s", w.servo->gain_m_per_N_s, {'(', 0, kInf, ')'});
  if (!(w.servo->max_speed_m_s > 0.0) || !std::isfinite(w.servo->max_speed_m_s))
    throw_out_of_range(who + ".max_speed_m_s", w.servo->max_speed_m_s, {'(', 0, kInf, ')'});
}

void World::initialize() {
  if (initialized_) fail("initialize: already initialized");
  const std::size_t nm = materials_.size();
  if (nm == 0) fail("initialize: no materials");
  for (const Material& m : materials_) validate(m);
  for (const Wall& w : walls_) validate_servo(w);
#ifdef _OPENMP
  constexpr int max_threads = 256;
#else
  constexpr int max_threads = 1;  // built without OpenMP
#endif
  if (settings_.threads < 1 || settings_.threads > max_threads)
    throw_out_of_range("settings.threads", settings_.threads, {'[', 1, double(max_threads), ']'});
  if (!(settings_.time_step_fraction > 0.0 && settings_.time_step_fraction <= 1.0))
    throw_out_of_range("settings.time_step_fraction", settings_.time_step_fraction, {'(', 0, 1, ']'});
  if (!(settings_.max_overlap_fraction > 0.0 && settings_.max_overlap_fraction <= 1.0))
    throw_out_of_range("settings.max_overlap_fraction", settings_.max_overlap_fraction, {'(', 0, 1, ']'});

  // which material pairs are in use: particle-particle and particle-wall
  std::vector<char> used_mat(nm, 0);
  double r_min = 1e300, r_max = 0.0;
  std::vector<double> r_min_of(nm, 1e300);
  for (std::size_t i = 0; i < p_.size(); ++i) {
    used_mat[p_.material[i]] = 1;
    r_min = std::min(r_min, p_.radius_m[i]);
    r_max = std::max(r_max, p_.radius_m[i]);
    r_min_of[p_.material[i]] = std::min(r_min_of[p_.material[i]], p_.radius_m[i]);
  }
  std::vector<char> used_pair(nm * nm, 0);
  for (std::size_t a = 0; a < nm; ++a)
    for (std::size_t b = 0; b < nm; ++b)
      if (used_mat[a] && used_mat[b]) used_pair[a * nm + b] = 1;
  for (const Wall& w : walls_)
    for (std::size_t a = 0; a < nm; ++a)
      if (used_mat[a]) used_pair[a * nm + w.material] = used_pair[w.material * nm + a] = 1;

  skin_ = settings_.skin_m.value_or(p_.size() ? 0.2 * r_min : 1e-3);
  if (!(skin_ > 0.0)) throw_out_of_range("settings.skin_m", skin_, {'(', 0, kInf, ')'});
  laws_.assign(nm * nm, PairLaw{});
  reach_.assign(nm * nm, skin_);
  for (std::size_t a = 0; a < nm; ++a) {
    for (std::size_t b = 0; b < nm; ++b) {
      if (!used_pair[a * nm + b]) continue;
      const std::string pair_name = materials_[a].name + "-" + materials_[b].name;
      if (!pair_props_[a * nm + b])
        fail("pair '" + pair_name + "' is in use but has no pair properties (set_pair_properties)");
      validate(*pair_props_[a * nm + b], pair_name);
      // R* bound: a wall contact has R* = r_i, a pair at most r_max / 2; r_max bounds both
      laws_[a * nm + b] = make_pair_law(materials_[a], materials_[b], *pair_props_[a * nm + b],
                                        settings_.models, r_max);
      reach_[a * nm + b] = laws_[a * nm + b].max_gap_m + skin_;
    }
  }

  // paper Eq. 14 per material with its smallest particle; the step is a fraction of it
  rayleigh_dt_ = 1e300;
  for (std::size_t a = 0; a < nm; ++a) {
    if (!used_mat[a]) continue;
    const Material& m = materials_[a];
    rayleigh_dt_ = std::min(rayleigh_dt_, core::rayleigh_time_step_s(r_min_of[a], m.density_kg_m3,
                                                                     shear_modulus_Pa(m), m.poisson_ratio));
  }
  if (settings_.time_step_s) {
    dt_ = *settings_.time_step_s;
    if (!(dt_ > 0.0)) throw_out_of_range("settings.time_step_s", dt_, {'(', 0, kInf, ')'});
    if (dt_ > rayleigh_dt_)
      fail("settings.time_step_s = " + format_number(dt_) + " s exceeds the stable limit, the Rayleigh time step " +
           format_number(rayleigh_dt_) + " s (paper Eq. 14)");
  } else {
    dt_ = settings_.time_step_fraction * (p_.size() ? rayleigh_dt_ : 1e-5);
  }
  if (p_.size() == 0) rayleigh_dt_ = 0.0;

  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (!std::isfinite(norm_squared(p_.position_m[i])) || !std::isfinite(norm_squared(p_.velocity_m_s[i])))
      fail("sphere " + std::to_string(p_.id[i]) + ": position_m and velocity_m_s must be finite");
    p_.force_N[i] = settings_.gravity_m_s2 * p_.gravity_mass_kg[i];
    p_.torque_Nm[i] = {};
    p_.rolling_magnitude_Nm[i] = 0.0;
  }
  initialized_ = true;
  rebuild_neighbors();
  compute_forces();
}

void World::rebuild_neighbors() {
  const std::size_t n = p_.size();
  const std::size_t nm = materials_.size();
  // 1. save active histories under stable keys
  SavedHistory saved;
  for (std::size_t i = 0; i + 1 < pairs_.first.size(); ++i)
    for (std::uint32_t e = pairs_.first[i]; e < pairs_.first[i + 1]; ++e)
      if (pairs_.active[e])
        saved.save(p_.id[i], p_.id[pairs_.other[e]], pairs_.history[e]);
  saved.finish();
  std::vector<SavedHistory> saved_wall(walls_.size());
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    for (std::size_t k = 0; k < walls_[w].candidates.size(); ++k)
      if (walls_[w].history[k].active || walls_[w].history[k].touched)
        saved_wall[w].save_key(p_.id[walls_[w].candidates[k]], walls_[w].history[k]);
    saved_wall[w].finish();
  }

  // 2. sort particles by cell
  double r_max = 0.0, reach_max = 0.0;
  for (std::size_t i = 0; i < n; ++i) r_max = std::max(r_max, p_.radius_m[i]);
  for (double r : reach_) reach_max = std::max(reach_max, r);
  const std::vector<std::uint32_t> order = sort_into_cells(p_.position_m, 2.0 * r_max + reach_max, grid_);
  p_.permute(order);
  for (std::size_t k = 0; k < n; ++k) slot_[p_.id[k]] = static_cast<std::uint32_t>(k);

  // 3. half list over the 27-cell stencil (j > i), with the pair's own reach
  pairs_.first.assign(n + 1, 0);
  pairs_.other.clear();
  pairs_.history.clear();
  pairs_.active.clear();
  pairs_.constants.clear();
  const bool jkr = settings_.models.normal == NormalModel::jkr;
  for (std::size_t i = 0; i < n; ++i) {
    pairs_.first[i] = static_cast<std::uint32_t>(pairs_.other.size());
    const std::uint32_t c = grid_.cell_of[i];
    const int ix = static_cast<int>(c % grid_.nx);
    const int iy = static_cast<int>((c / grid_.nx) % grid_.ny);
    const int iz = static_cast<int>(c / (static_cast<std::uint32_t>(grid_.nx) * grid_.ny));
    const Vec3 xi = p_.position_m[i];
    for (int dz = -1; dz <= 1; ++dz) {
      const int z = iz + dz;
      if (z < 0 || z >= grid_.nz) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const int y = iy + dy;
        if (y < 0 || y >= grid_.ny) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = ix + dx;
          if (x < 0 || x >= grid_.nx) continue;
          const int cell = grid_.cell_index(x, y, z);
          for (std::uint32_t j = std::max<std::uint32_t>(grid_.cell_start[cell], static_cast<std::uint32_t>(i + 1));
               j < grid_.cell_start[cell + 1]; ++j) {
            if (p_.body[i] != Particles::kNoBody && p_.body[i] == p_.body[j]) continue;  // same clump
            const double reach = p_.radius_m[i] + p_.radius_m[j] + reach_[p_.material[i] * nm + p_.material[j]];
            if (norm_squared(p_.position_m[j] - xi) < reach * reach) {
              pairs_.other.push_back(j);
              pairs_.history.push_back(saved.load(p_.id[i], p_.id[j]));
              pairs_.active.push_back(pairs_.history.back().active || pairs_.history.back().touched ? 1 : 0);
              pairs_.constants.push_back(pair_constants(i, j, jkr));
            }
          }
        }
      }
    }
  }
  pairs_.first[n] = static_cast<std::uint32_t>(pairs_.other.size());

  // 4. wall candidates: only the cells that overlap the wall's box grown by the farthest reach
  // (cells in index order, so the candidates stay in slot order)
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    Wall& wall = walls_[w];
    wall.candidates.clear();
    wall.history.clear();
    double grow = 0.0;
    for (std::size_t a = 0; a < nm; ++a) grow = std::max(grow, reach_[a * nm + wall.material]);
    grow += r_max;
    std::visit([&](const auto& shape) {
      const WallBounds b = bounds(shape);
      const CellRange cells = cells_overlapping(grid_, b.lo_m - Vec3{grow, grow, grow}, b.hi_m + Vec3{grow, grow, grow});
      for (int z = cells.lo[2]; z <= cells.hi[2]; ++z)
        for (int y = cells.lo[1]; y <= cells.hi[1]; ++y)
          for (int x = cells.lo[0]; x <= cells.hi[0]; ++x) {
            const int cell = grid_.cell_index(x, y, z);
            for (std::uint32_t i = grid_.cell_start[cell]; i < grid_.cell_start[cell + 1]; ++i) {
              const WallPoint wp = closest_point(shape, p_.position_m[i]);
              if (!wp.valid) continue;
              if (wp.distance_m < p_.radius_m[i] + reach_[p_.material[i] * nm + wall.material]) {
                wall.candidates.push_back(i);
                wall.history.push_back(saved_wall[w].load_key(p_.id[i]));
              }
            }
          }
    }, wall.shape);
  }
  partition_rows();
  travel_since_build_m_ = 0.0;
  wall_travel_since_build_m_ = 0.0;
  rebuild_requested_ = false;
  ++rebuilds_;
}

PairConstants World::pair_constants(std::size_t i, std::size_t j, bool jkr) const {
  PairConstants c;
  const double ri = p_.radius_m[i], rj = p_.radius_m[j];
  c.effective_radius_m = ri * rj / (ri + rj);
  const double inv_m = p_.inv_mass[i] + p_.inv_mass[j];
  c.effective_mass_kg = inv_m > 0.0 ? 1.0 / inv_m : 0.0;
  const double ii = p_.inertia_kg_m2[i] + p_.mass_kg[i] * ri * ri;
  const double ij = p_.inertia_kg_m2[j] + p_.mass_kg[j] * rj * rj;
  c.rolling_inertia_kg_m2 = ii * ij / (ii + ij);
  if (jkr) c.jkr_repulsion_factor = jkr_repulsion_factor(laws_[p_.material[i] * materials_.size() + p_.material[j]].jkr, c.effective_radius_m);
  return c;
}

// Splits the pair rows into contiguous chunks of about equal work (rows plus list entries): one
// chunk on one thread, else kChunksPerThread per thread, handed out dynamically so that a thread
// whose core is shared with other work takes fewer of them. A chunk writes reactions on slots
// inside it directly, and on slots past its end (the next cells, rows are cell-sorted) into its
// own halo buffer, added afterwards in chunk order: no atomics, and a fixed summation order for
// a given thread count (the chunks do not depend on which thread runs them).
void World::partition_rows() {
  constexpr std::size_t kChunksPerThread = 8;
  const auto t_count = static_cast<std::size_t>(settings_.threads);
  const std::size_t k_count = t_count == 1 ? 1 : kChunksPerThread * t_count;
  const std::size_t n = p_.size();
  chunks_.assign(k_count, {});
  const double total = static_cast<double>(n + pairs_.other.size());
  std::size_t row = 0;
  for (std::size_t t = 0; t < k_count; ++t) {
    Chunk& c = chunks_[t];
    c.begin = static_cast<std::uint32_t>(row);
    const double target = total * static_cast<double>(t + 1) / static_cast<double>(k_count);
    while (row < n && (t + 1 == k_count || static_cast<double>(row + pairs_.first[row]) < target)) ++row;
    c.end = static_cast<std::uint32_t>(row);
    c.halo_end = c.end;
    for (std::uint32_t e = pairs_.first[c.begin]; e < pairs_.first[c.end]; ++e)
      c.halo_end = std::max(c.halo_end, pairs_.other[e] + 1);
  }
  scratch_.resize(k_count);
  for (std::size_t t = 0; t < k_count; ++t) {
    const std::size_t h = chunks_[t].halo_end - chunks_[t].end;
    scratch_[t].force_N.assign(h, {});
    scratch_[t].torque_Nm.assign(h, {});
    scratch_[t].rolling_Nm.assign(h, 0.0);
  }
}

// Rare path. With threads the smallest slot wins, so the report does not depend on timing.
void World::record(SimulationError::Kind kind, std::uint32_t slot, double value) {
  SOILCAL_OMP(omp critical(soilcal_record))
  {
    if (!failure_.set || slot < failure_.slot) failure_ = {true, kind, slot, value};
  }
}

template <NormalModel N, RollingModel R>
void World::pair_forces() {
  const int t_count = settings_.threads;
  std::size_t contacts_total = 0;
  if (t_count == 1) {
    contacts_total = pair_rows<N, R, false>(chunks_[0], scratch_[0]);
  } else {
    const auto k_count = static_cast<std::ptrdiff_t>(chunks_.size());
    SOILCAL_OMP(omp parallel for num_threads(t_count) schedule(dynamic, 1) reduction(+ : contacts_total))
    for (std::ptrdiff_t k = 0; k < k_count; ++k) contacts_total += pair_rows<N, R, true>(chunks_[k], scratch_[k]);
  }
  // halo reactions, in chunk order
  for (std::size_t t = 0; t < chunks_.size(); ++t) {
    const Chunk& c = chunks_[t];
    Scratch& h = scratch_[t];
    for (std::uint32_t j = c.end; j < c.halo_end; ++j) {
      p_.force_N[j] += h.force_N[j - c.end];
      p_.torque_Nm[j] += h.torque_Nm[j - c.end];
      p_.rolling_magnitude_Nm[j] += h.rolling_Nm[j - c.end];
    }
  }
  contacts_ += contacts_total;
}

template <NormalModel N, RollingModel R, bool Threaded>
std::size_t World::pair_rows(const Chunk& chunk, Scratch& halo) {
  const std::size_t nm = materials_.size();
  const double dt = dt_;
  const double overlap_bound = settings_.max_overlap_fraction;
  std::size_t contacts = 0;
  Vec3* const force = p_.force_N.data();
  Vec3* const torque = p_.torque_Nm.data();
  double* const roll = p_.rolling_magnitude_Nm.data();
  const Vec3* const pos = p_.position_m.data();
  const Vec3* const vel = p_.velocity_m_s.data();
  const Vec3* const omega = p_.omega_rad_s.data();
  const double* const rad = p_.radius_m.data();
  const std::uint32_t* const mat = p_.material.data();
  const PairLaw* const laws = laws_.data();
  const std::uint32_t* const first = pairs_.first.data();
  const std::uint32_t* const other = pairs_.other.data();
  ContactHistory* const history = pairs_.history.data();
  std::uint8_t* const active = pairs_.active.data();
  const PairConstants* const constants = pairs_.constants.data();
  const std::uint32_t end = chunk.end;
  Vec3* const halo_force = halo.force_N.data();
  Vec3* const halo_torque = halo.torque_Nm.data();
  double* const halo_roll = halo.rolling_Nm.data();
  if constexpr (Threaded) {
    std::fill(halo.force_N.begin(), halo.force_N.end(), Vec3{});
    std::fill(halo.torque_Nm.begin(), halo.torque_Nm.end(), Vec3{});
    std::fill(halo.rolling_Nm.begin(), halo.rolling_Nm.end(), 0.0);
  }
  for (std::size_t i = chunk.begin; i < end; ++i) {
    const Vec3 xi = pos[i];
    const double ri = rad[i];
    const PairLaw* const row_laws = laws + mat[i] * nm;
    Vec3 fi{}, ti{};
    double roll_i = 0.0;
    for (std::uint32_t e = first[i]; e < first[i + 1]; ++e) {
      const std::uint32_t j = other[e];
      const Vec3 d = pos[j] - xi;
      const double rsq = norm_squared(d);
      const PairLaw& law = row_laws[mat[j]];
      const double rj = rad[j];
      const double touch = ri + rj + law.max_gap_m;
      if (rsq >= touch * touch) {  // reject non-touching neighbours before anything else
        if (active[e]) {
          history[e] = ContactHistory{};
          active[e] = 0;
        }
        continue;
      }
      ContactHistory& h = history[e];
      const double r = std::sqrt(rsq);
      ContactInput in;
      in.normal = d * (1.0 / r);
      in.overlap_m = ri + rj - r;
      const PairConstants& pc = constants[e];
      in.effective_radius_m = pc.effective_radius_m;
      in.effective_mass_kg = pc.effective_mass_kg;
      in.jkr_repulsion_factor = pc.jkr_repulsion_factor;
      const double li = ri - 0.5 * in.overlap_m, lj = rj - 0.5 * in.overlap_m;  // lever arms
      in.velocity_m_s = vel[i] - vel[j] + cross(li * omega[i] + lj * omega[j], in.normal);
      if constexpr (R == RollingModel::epsd) {
        in.omega_rel_rad_s = omega[i] - omega[j];
        in.rolling_inertia_kg_m2 = pc.rolling_inertia_kg_m2;
      }
      in.radius_i_m = ri;
      in.radius_j_m = rj;
      in.dt_s = dt;
      const ContactOutput out = resolve_contact<N, R>(law, in, h);
      active[e] = h.active || h.touched ? 1 : 0;
      if (!out.in_contact) continue;
      ++contacts;
      if (in.overlap_m > overlap_bound * std::min(ri, rj)) [[unlikely]]
        record(SimulationError::Kind::overlap, static_cast<std::uint32_t>(i), in.overlap_m);
      fi += out.force_N;
      const Vec3 nxf = cross(in.normal, out.tangential_N);
      ti += li * nxf;
      Vec3 tj = lj * nxf;
      if constexpr (R == RollingModel::epsd) {
        ti += out.rolling_torque_Nm;
        tj -= out.rolling_torque_Nm;
      }
      // reaction on j: own chunk directly, past its end (threads only) into the halo buffer
      if constexpr (R == RollingModel::constant_torque) roll_i += out.rolling_magnitude_i_Nm;
      if (!Threaded || j < end) {
        force[j] -= out.force_N;
        torque[j] += tj;
        if constexpr (R == RollingModel::constant_torque) roll[j] += out.rolling_magnitude_j_Nm;
      } else {
        halo_force[j - end] -= out.force_N;
        halo_torque[j - end] += tj;
        if constexpr (R == RollingModel::constant_torque) halo_roll[j - end] += out.rolling_magnitude_j_Nm;
      }
    }
    force[i] += fi;
    torque[i] += ti;
    roll[i] += roll_i;
  }
  return contacts;
}

template <NormalModel N, RollingModel R>
void World::wall_forces() {
  const std::size_t nm = materials_.size();
  for (Wall& wall : walls_) {
    wall.force_N = {};
    wall.torque_Nm = {};
    const Vec3 ref = reference_point(wall.shape);
    std::size_t contacts = 0;
    std::visit([&](const auto& shape) {
      for (std::size_t k = 0; k < wall.candidates.size(); ++k) {
        const std::uint32_t i = wall.candidates[k];
        const double ri = p_.radius_m[i];
        const PairLaw& law = laws_[p_.material[i] * nm + wall.material];
        ContactHistory& h = wall.history[k];
        const WallPoint wp = closest_point(shape, p_.position_m[i]);
        if (!wp.valid || wp.distance_m >= ri + law.max_gap_m) {
          if (h.active) h = ContactHistory{};
          continue;
        }
        ContactInput in;
        in.normal = wp.normal;
        in.overlap_m = ri - wp.distance_m;
        in.effective_radius_m = ri;                  // paper Eq. 7 with R_wall = infinity
        in.effective_mass_kg = p_.inv_mass[i] > 0.0 ? p_.mass_kg[i] : 0.0;
        const double li = wp.distance_m;             // centre to the wall surface
        in.velocity_m_s = p_.velocity_m_s[i] - wall.velocity_m_s + cross(li * p_.omega_rad_s[i], in.normal);
        if constexpr (R == RollingModel::epsd) {
          in.omega_rel_rad_s = p_.omega_rad_s[i];
          in.rolling_inertia_kg_m2 = p_.inertia_kg_m2[i] + p_.mass_kg[i] * ri * ri;
        }
        in.radius_i_m = ri;
        in.radius_j_m = 0.0;
        in.dt_s = dt_;
        const ContactOutput out = resolve_contact<N, R>(law, in, h);
        if (!out.in_contact) continue;
        ++contacts;
        if (in.overlap_m > settings_.max_overlap_fraction * ri) [[unlikely]]
          record(SimulationError::Kind::overlap, i, in.overlap_m);
        p_.force_N[i] += out.force_N;
        p_.torque_Nm[i] += li * cross(in.normal, out.tangential_N);
        if constexpr (R == RollingModel::constant_torque) {
          p_.rolling_magnitude_Nm[i] += out.rolling_magnitude_i_Nm;
        } else if constexpr (R == RollingModel::epsd) {
          p_.torque_Nm[i] += out.rolling_torque_Nm;
        }
        const Vec3 contact_point = p_.position_m[i] + li * in.normal;
        wall.force_N -= out.force_N;
        wall.torque_Nm -= cross(contact_point - ref, out.force_N);
      }
    }, wall.shape);
    wall_contacts_ += contacts;
  }
}

void World::compute_forces() {
  contacts_ = 0;
  wall_contacts_ = 0;
  dispatch(settings_.models, [&]<NormalModel N, RollingModel R>() {
    pair_forces<N, R>();
    wall_forces<N, R>();
  });
  bond_forces();
}

// Bonded pairs, after the contact loops and beside them (paper Eq. 11; EDEM lets the contact
// laws act on an overlapping bonded pair too). Serial in (a, b) order: bonds are few next to
// contacts, and their sums then do not depend on the thread count. Broken bonds are dropped.
void World::bond_forces() {
  if (bonds_.size() == 0) return;
  Vec3* const force = p_.force_N.data();
  Vec3* const torque = p_.torque_Nm.data();
  const Vec3* const pos = p_.position_m.data();
  const Vec3* const vel = p_.velocity_m_s.data();
  const Vec3* const omega = p_.omega_rad_s.data();
  const double* const rad = p_.radius_m.data();
  std::size_t kept = 0;
  for (std::size_t k = 0; k < bonds_.size(); ++k) {
    const std::uint32_t i = slot_[bonds_.a[k]], j = slot_[bonds_.b[k]];
    const Vec3 d = pos[j] - pos[i];
    const double r = norm(d);
    BondState& s = bonds_.state[k];
    if (r > 0.0) [[likely]] {
      BondInput in;
      in.normal = d * (1.0 / r);
      // the bond point halfway across the gap (or overlap), as the contact point of the pair loop
      const double half_overlap = 0.5 * (rad[i] + rad[j] - r);
      const double li = rad[i] - half_overlap, lj = rad[j] - half_overlap;
      in.velocity_m_s = vel[i] - vel[j] + cross(li * omega[i] + lj * omega[j], in.normal);
      in.omega_rel_rad_s = omega[i] - omega[j];
      in.spin_rad_s = 0.5 * dot(omega[i] + omega[j], in.normal);
      in.dt_s = dt_;
      const BondResult out = update_bond(bonds_.laws[bonds_.law[k]], in, s);
      if (out.broke != BondBreak::none) [[unlikely]] {
        ++(out.broke == BondBreak::normal ? broken_.normal : broken_.shear);
        continue;  // removed: from now on the pair meets only the contact laws
      }
      force[i] += out.force_N;
      force[j] -= out.force_N;
      // lever-arm torques of the shear force, as in the pair loop, plus the bond moment
      const Vec3 nxf = cross(in.normal, s.shear_N);
      torque[i] += li * nxf + out.moment_Nm;
      torque[j] += lj * nxf - out.moment_Nm;
    }
    if (kept != k) {
      bonds_.a[kept] = bonds_.a[k];
      bonds_.b[kept] = bonds_.b[k];
      bonds_.law[kept] = bonds_.law[k];
      bonds_.state[kept] = s;
    }
    ++kept;
  }
  bonds_.a.resize(kept);
  bonds_.b.resize(kept);
  bonds_.law.resize(kept);
  bonds_.state.resize(kept);
}

std::size_t World::form_bonds(const BondProperties& bond, const BondSelection& sel) {
  if (!initialized_) fail("form_bonds: call it after initialize() (bonds form between steps)");
  validate(bond);
  if (!(sel.contact_radius_factor > 0.0 && sel.contact_radius_factor <= 2.0))
    throw_out_of_range("bond selection.contact_radius_factor", sel.contact_radius_factor, {'(', 0, 2, ']'});
  const std::size_t nm = materials_.size();
  std::vector<char> selected(nm, sel.materials.empty() ? 1 : 0);
  for (const MaterialId m : sel.materials) {
    if (m >= nm)
      throw_out_of_range("bond selection.materials: material id", m, {'[', 0, double(nm), ')'});
    selected[m] = 1;
  }
  const BondLaw law = make_bond_law(bond);
  const double factor = sel.contact_radius_factor;
  const std::size_t n = p_.size();

  std::vector<std::uint64_t> existing(bonds_.size());
  for (std::size_t k = 0; k < bonds_.size(); ++k) existing[k] = BondList::key(bonds_.a[k], bonds_.b[k]);
  // bonds_ is sorted by (a, b), so `existing` is sorted

  // candidate pairs from a cell grid of its own (the Verlet list's reach is too short)
  double r_max = 0.0;
  for (std::size_t i = 0; i < n; ++i) r_max = std::max(r_max, p_.radius_m[i]);
  CellGrid grid;
  const std::vector<std::uint32_t> order = sort_into_cells(p_.position_m, 2.0 * factor * r_max, grid);
  std::vector<std::uint64_t> fresh;
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t i = order[k];
    if (!selected[p_.material[i]]) continue;
    const std::uint32_t c = grid.cell_of[k];
    const int ix = static_cast<int>(c % grid.nx);
    const int iy = static_cast<int>((c / grid.nx) % grid.ny);
    const int iz = static_cast<int>(c / (static_cast<std::uint32_t>(grid.nx) * grid.ny));
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = ix + dx, y = iy + dy, z = iz + dz;
          if (x < 0 || x >= grid.nx || y < 0 || y >= grid.ny || z < 0 || z >= grid.nz) continue;
          const int cell = grid.cell_index(x, y, z);
          for (std::uint32_t m = std::max<std::uint32_t>(grid.cell_start[cell], static_cast<std::uint32_t>(k + 1));
               m < grid.cell_start[cell + 1]; ++m) {
            const std::uint32_t j = order[m];
            if (!selected[p_.material[j]]) continue;
            if (p_.body[i] != Particles::kNoBody && p_.body[i] == p_.body[j]) continue;  // one clump
            if (!sel.include_fixed_pairs && p_.inv_mass[i] == 0.0 && p_.inv_mass[j] == 0.0) continue;
            const double reach = factor * (p_.radius_m[i] + p_.radius_m[j]);
            if (!(norm_squared(p_.position_m[j] - p_.position_m[i]) < reach * reach)) continue;
            const std::uint64_t key = BondList::key(std::min(p_.id[i], p_.id[j]), std::max(p_.id[i], p_.id[j]));
            if (std::binary_search(existing.begin(), existing.end(), key)) continue;
            fresh.push_back(key);
          }
        }
  }
  std::sort(fresh.begin(), fresh.end());

  // the bonds must not be what limits the step: 1/omega >= 5 dt for each bond mode
  constexpr double steps_per_radian = 5.0;
  for (const std::uint64_t key : fresh) {
    const auto ida = static_cast<std::uint32_t>(key >> 32), idb = static_cast<std::uint32_t>(key & 0xffffffffu);
    const std::uint32_t i = slot_[ida], j = slot_[idb];
    const Vec3 d = p_.position_m[j] - p_.position_m[i];
    const double r = norm(d);
    const Vec3 nrm = r > 0.0 ? d * (1.0 / r) : Vec3{0, 0, 1};
    const double half_overlap = 0.5 * (p_.radius_m[i] + p_.radius_m[j] - r);
    // rotational compliance of each side: 1/I and the lever arm of the bond point (for a clump
    // member, from the clump's centre of mass)
    auto side = [&](std::uint32_t s, double lever) {
      if (p_.inv_mass[s] == 0.0) return std::pair{0.0, 0.0};
      const Vec3 point = p_.position_m[s] + lever * nrm;
      const double arm = p_.body[s] == Particles::kNoBody ? std::abs(lever)
                                                           : norm(point - clumps_[p_.body[s]].position_m);
      return std::pair{1.0 / p_.inertia_kg_m2[s], arm};
    };
    const auto [inv_ii, arm_i] = side(i, p_.radius_m[i] - half_overlap);
    const auto [inv_ij, arm_j] = side(j, -(p_.radius_m[j] - half_overlap));
    const double inv_m = p_.inv_mass[i] + p_.inv_mass[j];
    const double inv_rot = inv_ii + inv_ij;
    const double w2_normal = std::max(law.normal_N_m * inv_m, law.bend_Nm_rad * inv_rot);
    const double w2_shear = std::max(law.shear_N_m * (inv_m + arm_i * arm_i * inv_ii + arm_j * arm_j * inv_ij),
                                     law.twist_Nm_rad * inv_rot);
    const double w2 = std::max(w2_normal, w2_shear);
    if (w2 > 0.0 && 1.0 / std::sqrt(w2) < steps_per_radian * dt_) {
      const bool by_normal = w2_normal >= w2_shear;
      fail("bond." + std::string(by_normal ? "normal_stiffness_N_m3 = " + format_number(bond.normal_stiffness_N_m3)
                                           : "shear_stiffness_N_m3 = " + format_number(bond.shear_stiffness_N_m3)) +
           " is too stiff for the time step: spheres " + std::to_string(ida) + " and " + std::to_string(idb) +
           " get 1/omega = sqrt(m*/k) = " + format_number(1.0 / std::sqrt(w2)) + " s, below the allowed " +
           format_number(steps_per_radian) + " x time_step_s = " + format_number(steps_per_radian * dt_) +
           " s (lower the stiffness or the time step)");
    }
  }
  if (fresh.empty()) return 0;

  // merge, keeping (a, b) order
  const auto law_index = static_cast<std::uint32_t>(bonds_.laws.size());
  bonds_.laws.push_back(law);
  std::vector<std::pair<std::uint64_t, std::size_t>> all;  // key, old index or npos for fresh
  constexpr std::size_t npos = static_cast<std::size_t>(-1);
  all.reserve(existing.size() + fresh.size());
  for (std::size_t k = 0; k < existing.size(); ++k) all.emplace_back(existing[k], k);
  for (const std::uint64_t key : fresh) all.emplace_back(key, npos);
  std::sort(all.begin(), all.end());
  BondList merged;
  merged.laws = std::move(bonds_.laws);
  for (const auto& [key, old] : all) {
    merged.a.push_back(static_cast<std::uint32_t>(key >> 32));
    merged.b.push_back(static_cast<std::uint32_t>(key & 0xffffffffu));
    merged.law.push_back(old == npos ? law_index : bonds_.law[old]);
    merged.state.push_back(old == npos ? BondState{} : bonds_.state[old]);
  }
  bonds_ = std::move(merged);
  return fresh.size();
}

std::vector<BondInfo> World::bonds() const {
  std::vector<BondInfo> out;
  out.reserve(bonds_.size());
  for (std::size_t k = 0; k < bonds_.size(); ++k) {
    const std::uint32_t i = slot_[bonds_.a[k]], j = slot_[bonds_.b[k]];
    const Vec3 d = p_.position_m[j] - p_.position_m[i];
    const double r = norm(d);
    const Vec3 n = r > 0.0 ? d * (1.0 / r) : Vec3{};
    const BondState& s = bonds_.state[k];
    BondInfo b;
    b.a = bonds_.a[k];
    b.b = bonds_.b[k];
    b.force_N = s.normal_N * n + s.shear_N;
    b.moment_Nm = s.twist_Nm * n + s.bend_Nm;
    b.normal_force_N = s.normal_N;
    const BondStresses st = bond_stresses(bonds_.laws[bonds_.law[k]], s);
    b.normal_stress_Pa = st.normal_Pa;
    b.shear_stress_Pa = st.shear_Pa;
    out.push_back(b);
  }
  return out;
}

// Constant-torque rolling of particle slot i: one limited torque from the summed magnitude
// (rolling_constant_torque.hpp), evaluated with the spin the forces saw (mid-step).
Vec3 World::rolling_torque(std::size_t i) const {
  if (settings_.models.rolling != RollingModel::constant_torque || !(p_.rolling_magnitude_Nm[i] > 0.0))
    return {};
  return limited_rolling_torque(p_.rolling_magnitude_Nm[i], p_.omega_rad_s[i], p_.inertia_kg_m2[i], dt_);
}

Vec3 World::velocity_at(std::size_t i) const {
  if (synchronized_) return p_.velocity_m_s[i];
  return p_.velocity_m_s[i] + (0.5 * dt_ * p_.inv_mass[i]) * p_.force_N[i];
}

Vec3 World::omega_at(std::size_t i) const {
  if (synchronized_) return p_.omega_rad_s[i];
  return p_.omega_rad_s[i] + (0.5 * dt_ * p_.inv_inertia[i]) * (p_.torque_Nm[i] + rolling_torque(i));
}

// Velocity Verlet as one fused pass per step (leapfrog form): the stored velocities are the
// mid-step ones that the contact forces use; the second half-kick of step n and the first of
// step n+1 are one kick by dt. Accessors add the missing half-kick for full-step readouts.
// The same pass applies the rolling torque, checks for divergence, drifts, and clears forces.
bool World::step() {
  if (!initialized_ || error_) return false;
  const double dt = dt_;
  const double kick = synchronized_ ? 0.5 * dt : dt;
  const std::size_t n = p_.size();
  const double vmax2 = settings_.max_speed_m_s * settings_.max_speed_m_s;
  const bool constant_torque = settings_.models.rolling == RollingModel::constant_torque;
  const Vec3 g = settings_.gravity_m_s2;
  double max_v2 = 0.0;
  // clumps: loads from the last evaluation, before the fused pass clears the spheres' forces
  clump_loads_.resize(clumps_.size());
  for (std::size_t c = 0; c < clumps_.size(); ++c) clump_loads_[c] = clump_load(clumps_[c]);
  Vec3* const pos = p_.position_m.data();
  Vec3* const vel = p_.velocity_m_s.data();
  Vec3* const omega = p_.omega_rad_s.data();
  Vec3* const force = p_.force_N.data();
  Vec3* const torque = p_.torque_Nm.data();
  double* const roll = p_.rolling_magnitude_Nm.data();
  const int t_count = settings_.threads;
  // dynamic blocks: a thread on a shared core takes fewer (each particle's update is independent)
  SOILCAL_OMP(omp parallel for num_threads(t_count) if (t_count > 1) schedule(dynamic, 2048) reduction(max : max_v2))
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 tau = torque[i];
    if (constant_torque && roll[i] > 0.0)
      tau += limited_rolling_torque(roll[i], omega[i], p_.inertia_kg_m2[i], dt);
    const Vec3 v = vel[i] + (kick * p_.inv_mass[i]) * force[i];
    const Vec3 w = omega[i] + (kick * p_.inv_inertia[i]) * tau;
    const double v2 = norm_squared(v);
    if (!(v2 <= vmax2) || !std::isfinite(norm_squared(w))) [[unlikely]]
      record(std::isfinite(v2) && std::isfinite(norm_squared(w)) ? SimulationError::Kind::speed
                                                                 : SimulationError::Kind::not_finite,
             static_cast<std::uint32_t>(i), std::sqrt(v2));
    max_v2 = std::max(max_v2, v2);
    vel[i] = v;
    omega[i] = w;
    pos[i] += dt * v;
    force[i] = g * p_.gravity_mass_kg[i];
    torque[i] = {};
    roll[i] = 0.0;
  }
  // the pass moved clump members as free spheres; place them by their clump instead
  if (!clumps_.empty()) max_v2 = std::max(max_v2, integrate_clumps(clump_loads_, kick));
  synchronized_ = false;
  double wall_speed = 0.0;
  for (Wall& wall : walls_) {
    if (wall.servo) {  // force control from the last evaluation's wall force
      const Vec3 n = std::holds_alternative<PlaneWall>(wall.shape) ? std::get<PlaneWall>(wall.shape).normal
                                                                   : std::get<RectangleWall>(wall.shape).normal;
      const double measured = -dot(wall.force_N, n);
      // no contact yet: approach at full speed; then the proportional law
      const double v = measured == 0.0 && wall.servo->target_force_N > 0.0
                           ? wall.servo->max_speed_m_s
                           : std::clamp(wall.servo->gain_m_per_N_s * (wall.servo->target_force_N - measured),
                                        -wall.servo->max_speed_m_s, wall.servo->max_speed_m_s);
      wall.velocity_m_s = v * n;
    }
    if (norm_squared(wall.velocity_m_s) > 0.0) translate(wall.shape, dt * wall.velocity_m_s);
    wall_speed = std::max(wall_speed, norm(wall.velocity_m_s));
  }
  time_s_ += dt;
  ++steps_;
  if (failure_.set) [[unlikely]] return finish_step();
  // Verlet skin: no particle moved more than the sum of per-step maximum speeds times dt; two
  // particles close in by at most twice that, a particle and a wall by that plus the wall travel
  travel_since_build_m_ += std::sqrt(max_v2) * dt;
  wall_travel_since_build_m_ += wall_speed * dt;
  if (rebuild_requested_ || 2.0 * travel_since_build_m_ > skin_ ||
      travel_since_build_m_ + wall_travel_since_build_m_ > skin_)
    rebuild_neighbors();
  compute_forces();
  return finish_step();
}

bool World::finish_step() {
  if (!failure_.set) [[likely]] return true;
  SimulationError e;
  e.kind = failure_.kind;
  e.particle = p_.id[failure_.slot];
  e.time_s = time_s_;
  const std::string who = "particle " + std::to_string(e.particle) + " at t = " + format_number(time_s_) + " s (step " +
                          std::to_string(steps_) + ")";
  switch (e.kind) {
    case SimulationError::Kind::not_finite: e.message = who + ": velocity is not finite"; break;
    case SimulationError::Kind::speed:
      e.message = who + ": speed " + format_number(failure_.value) + " m/s exceeds max_speed_m_s = " +
                  format_number(settings_.max_speed_m_s);
      break;
    case SimulationError::Kind::overlap:
      e.message = who + ": overlap " + format_number(failure_.value) + " m exceeds max_overlap_fraction = " +
                  format_number(settings_.max_overlap_fraction) + " of its radius";
      break;
  }
  error_ = e;
  return false;
}

bool World::advance(double duration_s) {
  if (!initialized_ || error_) return false;
  const auto n = static_cast<std::uint64_t>(std::llround(duration_s / dt_));
  for (std::uint64_t k = 0; k < n; ++k)
    if (!step()) return false;
  return true;
}

EnergyReport World::energy() const {
  EnergyReport r;
  const std::size_t nm = materials_.size();
  for (std::size_t c = 0; c < clumps_.size(); ++c) {
    const Clump& k = clumps_[c];
    const Vec3 l = clump_angular_momentum(static_cast<ClumpId>(c));
    r.translational_J += 0.5 * k.mass_kg * norm_squared(clump_velocity_m_s(static_cast<ClumpId>(c)));
    r.rotational_J += 0.5 * dot(l, clump_omega(k, l));
    r.gravitational_J -= k.mass_kg * dot(settings_.gravity_m_s2, k.position_m);
  }
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (p_.inv_mass[i] == 0.0 || p_.body[i] != Particles::kNoBody) continue;
    r.translational_J += 0.5 * p_.mass_kg[i] * norm_squared(velocity_at(i));
    r.rotational_J += 0.5 * p_.inertia_kg_m2[i] * norm_squared(omega_at(i));
    r.gravitational_J -= p_.mass_kg[i] * dot(settings_.gravity_m_s2, p_.position_m[i]);
  }
  auto spring = [&](const PairLaw& law, double overlap, double rstar, const ContactHistory& h) {
    if (overlap <= 0.0) return 0.0;
    const ContactGeometry g{overlap, rstar};
    const double kt = 8.0 * law.effective_shear_modulus_Pa * std::sqrt(rstar * overlap);
    return hertz_elastic_energy_J(law.hertz, g) + 0.5 * kt * norm_squared(h.shear_m);
  };
  for (std::size_t i = 0; i + 1 < pairs_.first.size(); ++i)
    for (std::uint32_t e = pairs_.first[i]; e < pairs_.first[i + 1]; ++e) {
      const std::uint32_t j = pairs_.other[e];
      const double ri = p_.radius_m[i], rj = p_.radius_m[j];
      const double overlap = ri + rj - norm(p_.position_m[j] - p_.position_m[i]);
      r.elastic_J += spring(laws_[p_.material[i] * nm + p_.material[j]], overlap, ri * rj / (ri + rj),
                            pairs_.history[e]);
    }
  for (const Wall& w : walls_)
    std::visit([&](const auto& shape) {
      for (std::size_t k = 0; k < w.candidates.size(); ++k) {
        const std::uint32_t i = w.candidates[k];
        const WallPoint wp = closest_point(shape, p_.position_m[i]);
        if (!wp.valid) continue;
        r.elastic_J += spring(laws_[p_.material[i] * nm + w.material], p_.radius_m[i] - wp.distance_m,
                              p_.radius_m[i], w.history[k]);
      }
    }, w.shape);
  for (std::size_t k = 0; k < bonds_.size(); ++k)
    r.bond_J += bond_elastic_energy_J(bonds_.laws[bonds_.law[k]], bonds_.state[k]);
  return r;
}

}  // namespace soilcal::core
