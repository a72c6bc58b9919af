// World time loop: the fused velocity-Verlet pass, the clump integrator, servo walls, and the
// full-step readouts (velocities, energy) that add the half-kick the leapfrog form leaves out.
#include "core/world.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/range_error.hpp"
#include "core/world_detail.hpp"

namespace soilcal::core {

using detail::fail;
using detail::kInf;

// The fused pass over particles [begin, end): rolling-torque limit, kick, divergence check,
// drift, force clear and gravity. Returns the largest squared speed.
double World::particle_pass(std::size_t begin, std::size_t end, double kick) {
  const double dt = dt_;
  const double vmax2 = settings_.max_speed_m_s * settings_.max_speed_m_s;
  const bool constant_torque = settings_.models.rolling == RollingModel::constant_torque;
  const Vec3 g = settings_.gravity_m_s2;
  Vec3* const pos = p_.position_m.data();
  Vec3* const vel = p_.velocity_m_s.data();
  Vec3* const omega = p_.omega_rad_s.data();
  Vec3* const force = p_.force_N.data();
  Vec3* const torque = p_.torque_Nm.data();
  double* const roll = p_.rolling_magnitude_Nm.data();
  double max_v2 = 0.0;
  for (std::size_t i = begin; i < end; ++i) {
    const Vec3 v = vel[i] + (kick * p_.inv_mass[i]) * force[i];
    Vec3 w = omega[i] + (kick * p_.inv_inertia[i]) * torque[i];
    if (constant_torque && roll[i] > 0.0)  // against the spin the kick gives (rolling_constant_torque.hpp)
      w += (kick * p_.inv_inertia[i]) * limited_rolling_torque(roll[i], w, p_.inertia_kg_m2[i], kick);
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
  return max_v2;
}

// Velocity Verlet as one fused pass per step (leapfrog form): the stored velocities are the
// mid-step ones that the contact forces use; the second half-kick of step n and the first of
// step n+1 are one kick by dt. Accessors add the missing half-kick for full-step readouts.
bool World::step() {
  if (!initialized_ || error_) return false;
  const double dt = dt_;
  const double kick = synchronized_ ? 0.5 * dt : dt;
  const std::size_t n = p_.size();
  // clumps: loads from the last evaluation, before the fused pass clears the spheres' forces
  clump_loads_.resize(clumps_.size());
  for (std::size_t c = 0; c < clumps_.size(); ++c) clump_loads_[c] = clump_load(clumps_[c]);
  double max_v2 = 0.0;
  constexpr std::size_t kBlock = 2048;  // blocks handed out one by one: a thread on a shared core takes fewer
  if (settings_.threads == 1 || n <= kBlock) {
    max_v2 = particle_pass(0, n, kick);
  } else {
    block_max_v2_.assign((n + kBlock - 1) / kBlock, 0.0);
    team().run(block_max_v2_.size(), [&](std::size_t k) {
      block_max_v2_[k] = particle_pass(k * kBlock, std::min(n, (k + 1) * kBlock), kick);
    });
    for (double v2 : block_max_v2_) max_v2 = std::max(max_v2, v2);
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
                           : std::clamp(wall.servo->gain_m_s_per_N * (wall.servo->target_force_N - measured),
                                        -wall.servo->max_speed_m_s, wall.servo->max_speed_m_s);
      wall.velocity_m_s = v * n;
    }
    if (norm_squared(wall.velocity_m_s) > 0.0) translate(wall.shape, dt * wall.velocity_m_s);
    wall_speed = std::max(wall_speed, norm(wall.velocity_m_s));
  }
  move_meshes(dt);  // core/world_mesh.cpp (meshes have their own skin check)
  time_s_ += dt;
  ++steps_;
  if (failure_.set) [[unlikely]]
    return finish_step();
  // Verlet skin: no particle moved more than the sum of per-step maximum speeds times dt; two
  // particles close in by at most twice that, a particle and a wall by that plus the wall travel
  travel_since_build_m_ += std::sqrt(max_v2) * dt;
  wall_travel_since_build_m_ += wall_speed * dt;
  if (rebuild_requested_ || 2.0 * travel_since_build_m_ > skin_ ||
      travel_since_build_m_ + wall_travel_since_build_m_ > skin_)
    rebuild_neighbors();
  compute_forces();
  pair_contact_steps_ += contacts_;
  wall_contact_steps_ += wall_contacts_;
  return finish_step();
}

bool World::finish_step() {
  if (!failure_.set) [[likely]]
    return true;
  SimulationError e;
  e.kind = failure_.kind;
  e.particle = p_.id[failure_.slot];
  e.time_s = time_s_;
  const std::string who = "particle " + std::to_string(e.particle) + " at t = " + format_number(time_s_) + " s (step " +
                          std::to_string(steps_) + ")";
  switch (e.kind) {
    case SimulationError::Kind::not_finite: e.message = who + ": velocity is not finite"; break;
    case SimulationError::Kind::speed:
      e.message = who + ": speed " + format_number(failure_.value) +
                  " m/s exceeds max_speed_m_s = " + format_number(settings_.max_speed_m_s);
      break;
    case SimulationError::Kind::overlap:
      e.message = who + ": overlap " + format_number(failure_.value) +
                  " m exceeds max_overlap_fraction = " + format_number(settings_.max_overlap_fraction) +
                  " of its radius";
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
    l.torque_Nm += p_.torque_Nm[k] + rolling_torque(k, dt_) + cross(p_.position_m[k] - c.position_m, p_.force_N[k]);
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

// Constant-torque rolling of particle slot i over a kick of `kick_s`: one limited torque from
// the summed magnitude against the spin the other torques give (rolling_constant_torque.hpp),
// as particle_pass applies it.
Vec3 World::rolling_torque(std::size_t i, double kick_s) const {
  if (settings_.models.rolling != RollingModel::constant_torque || !(p_.rolling_magnitude_Nm[i] > 0.0)) return {};
  const Vec3 w = p_.omega_rad_s[i] + (kick_s * p_.inv_inertia[i]) * p_.torque_Nm[i];
  return limited_rolling_torque(p_.rolling_magnitude_Nm[i], w, p_.inertia_kg_m2[i], kick_s);
}

Vec3 World::velocity_at(std::size_t i) const {
  if (synchronized_) return p_.velocity_m_s[i];
  return p_.velocity_m_s[i] + (0.5 * dt_ * p_.inv_mass[i]) * p_.force_N[i];
}

Vec3 World::omega_at(std::size_t i) const {
  if (synchronized_) return p_.omega_rad_s[i];
  return p_.omega_rad_s[i] + (0.5 * dt_ * p_.inv_inertia[i]) * (p_.torque_Nm[i] + rolling_torque(i, 0.5 * dt_));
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
      r.elastic_J +=
          spring(laws_[p_.material[i] * nm + p_.material[j]], overlap, ri * rj / (ri + rj), pairs_.history[e]);
    }
  for (const Wall& w : walls_)
    std::visit(
        [&](const auto& shape) {
          for (std::size_t k = 0; k < w.candidates.size(); ++k) {
            const std::uint32_t i = w.candidates[k];
            const WallPoint wp = closest_point(shape, p_.position_m[i]);
            if (!wp.valid) continue;
            r.elastic_J += spring(laws_[p_.material[i] * nm + w.material], p_.radius_m[i] - wp.distance_m,
                                  p_.radius_m[i], w.history[k]);
          }
        },
        w.shape);
  for (std::size_t k = 0; k < bonds_.size(); ++k)
    r.bond_J += bond_elastic_energy_J(bonds_.laws[bonds_.law[k]], bonds_.state[k]);
  return r;
}

}  // namespace soilcal::core
