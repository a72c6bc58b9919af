#include "core/scenes/settle_scene.hpp"

#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <random>
#include <stdexcept>

#include "core/range_error.hpp"
#include "core/world.hpp"

namespace soilcal::core {

SettleGeometry settle_geometry(const SettleOptions& o) {
  if (o.particles < 1 || o.particles > 50'000'000)
    throw_out_of_range("settle.particles", o.particles, {'[', 1, 5e7, ']'});
  const auto n = static_cast<int>(std::llround(std::cbrt(static_cast<double>(o.particles))));
  const double spacing = 3.2e-3;
  const double half_lattice = 0.5 * (n - 1) * spacing;
  SettleGeometry g;
  g.half_box_m = half_lattice + 2e-3;
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> jitter(-0.08e-3, 0.08e-3);
  g.centres_m.reserve(static_cast<std::size_t>(n) * n * n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        Vec3 x{-half_lattice + i * spacing, -half_lattice + j * spacing, 1.6e-3 + k * spacing};
        if (o.dense) x += Vec3{jitter(rng), jitter(rng), jitter(rng)};
        g.centres_m.push_back(x);
      }
  return g;
}

SettleResult run_settle(const SettleOptions& o) {
  if (o.steps < 1) throw_out_of_range("settle.steps", o.steps, {'[', 1, std::numeric_limits<double>::infinity(), ')'});
  const SettleGeometry g = settle_geometry(o);
  const double half_box = g.half_box_m;

  WorldSettings s;
  s.gravity_m_s2 = {0, 0, -9.81};
  s.models.normal = o.jkr ? NormalModel::jkr : NormalModel::hertz;
  s.models.rolling = RollingModel::constant_torque;
  s.time_step_s = 1e-5;
  s.skin_m = o.skin_m;
  s.threads = o.threads;
  World w(s);
  const MaterialId soil = w.add_material({"soil", 8.4e6, 0.4, 2650.0});
  PairProperties p;
  p.restitution = 0.2;
  p.sliding_friction = 0.6;
  p.rolling_friction = o.rolling_friction;
  p.surface_energy_J_m2 = o.jkr ? 0.33 : 0.0;
  w.set_pair_properties(soil, soil, p);
  w.add_wall("floor", PlaneWall{{0, 0, 0}, {0, 0, 1}}, soil);
  w.add_wall("-x", PlaneWall{{-half_box, 0, 0}, {1, 0, 0}}, soil);
  w.add_wall("+x", PlaneWall{{half_box, 0, 0}, {-1, 0, 0}}, soil);
  w.add_wall("-y", PlaneWall{{0, -half_box, 0}, {0, 1, 0}}, soil);
  w.add_wall("+y", PlaneWall{{0, half_box, 0}, {0, -1, 0}}, soil);
  for (const Vec3& x : g.centres_m) w.add_sphere({x, g.radius_m, soil});
  w.initialize();

  SettleResult r;
  r.particles = w.particle_count();
  auto cpu_now = [] {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  };
  const double c0 = cpu_now();
  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint64_t k = 0; k < o.steps; ++k) {
    if (!w.step()) {
      r.ok = false;
      r.error = w.error() ? w.error()->message : "stopped";
      break;
    }
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.cpu_s = cpu_now() - c0;
  r.steps = w.steps();
  r.particle_steps_per_s = r.wall_s > 0 ? static_cast<double>(r.particles) * r.steps / r.wall_s : 0.0;
  r.contacts = w.contact_count();
  r.pair_contacts = w.pair_contact_count();
  r.wall_contacts = w.wall_contact_count();
  r.neighbor_rebuilds = w.neighbor_rebuilds();
  const auto particle_steps = static_cast<double>(r.particles) * static_cast<double>(r.steps);
  if (particle_steps > 0.0) {
    r.mean_pair_contacts_per_particle = static_cast<double>(w.pair_contact_steps()) / particle_steps;
    r.mean_wall_contacts_per_particle = static_cast<double>(w.wall_contact_steps()) / particle_steps;
  }
  for (ParticleId id = 0; id < r.particles; ++id) {
    const Vec3 x = w.position_m(id);
    r.position_sum_m += x.x + x.y + x.z;
  }
  return r;
}

}  // namespace soilcal::core
