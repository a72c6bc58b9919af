#pragma once
/// EDEM's standard rolling friction ("type A", constant directional torque):
///   tau_i = -mu_r |F_n| R_i omega_i / |omega_i|
/// with each particle's own radius and absolute spin. |F_n| is the repulsive normal force (the
/// friction-cap force, so JKR's attraction does not cancel rolling resistance at rest).
///
/// At rest: a constant torque flips sign every step once omega is small, so a heap never comes
/// to rest. The torques of all contacts of a particle are therefore summed as a magnitude M_i and
/// applied once per step against the spin the step's other torques T_i would produce,
///   omega* = omega_i + dt T_i / I_i,   tau_i = -min(M_i, I_i |omega*| / dt) omega*/|omega*|,
/// so rolling friction acts like static friction: it holds a particle whose driving torque is
/// below M_i still, stops a spin within one step, and never reverses it. (Limiting against the
/// spin before the step, omega_i, let a steady driving torque keep a residual spin T dt / I: heaps
/// crept and never settled.) LIGGGHTS' `rolling_friction cdt` has no such limit and uses the
/// relative spin omega_i - omega_j with R* (R for a wall): for a sphere on a wall the two agree;
/// for equal spheres its coefficient is 2 mu_r for the same limiting torque.

#include <algorithm>

#include "core/vec3.hpp"

namespace soilcal::core {

/// Contribution of one contact to particle i's rolling torque magnitude: mu_r |F_n| R_i.
inline double rolling_constant_torque_magnitude(double rolling_friction, double repulsive_N, double radius_m) {
  return rolling_friction * repulsive_N * radius_m;
}

/// The torque applied to a particle with summed magnitude `magnitude_Nm` over a kick of `dt_s`,
/// where `omega` is the spin the kick would give without rolling friction (omega* above) and
/// `inertia_kg_m2` the moment of inertia; limited so it cannot reverse that spin.
inline Vec3 limited_rolling_torque(double magnitude_Nm, const Vec3& omega, double inertia_kg_m2, double dt_s) {
  const double w2 = norm_squared(omega);
  if (!(magnitude_Nm > 0.0) || !(w2 > 0.0)) return {};
  const double w = std::sqrt(w2);
  const double m = std::min(magnitude_Nm, inertia_kg_m2 * w / dt_s);
  return omega * (-m / w);
}

}  // namespace soilcal::core
