#pragma once
/// EDEM's standard rolling friction ("type A", constant directional torque):
///   tau_i = -mu_r |F_n| R_i omega_i / |omega_i|
/// with each particle's own radius and absolute spin. |F_n| is the repulsive normal force (the
/// friction-cap force, so JKR's attraction does not cancel rolling resistance at rest).
///
/// At-rest fix: a constant torque flips sign every step once omega is small, so a heap never
/// comes to rest. The torques of all contacts of a particle are therefore summed as a magnitude
/// M_i and applied once per step as  tau_i = -min(M_i, I_i |omega_i| / dt) omega_i/|omega_i|:
/// rolling friction can stop a spin within one step but never reverse it.

#include <algorithm>

#include "core/vec3.hpp"

namespace soilcal::core {

/// Contribution of one contact to particle i's rolling torque magnitude: mu_r |F_n| R_i.
inline double rolling_constant_torque_magnitude(double rolling_friction, double repulsive_N, double radius_m) {
  return rolling_friction * repulsive_N * radius_m;
}

/// The torque applied to a particle with summed magnitude `magnitude_Nm`, spin `omega`,
/// moment of inertia `inertia_kg_m2`, step `dt_s`; limited so it cannot reverse the spin.
inline Vec3 limited_rolling_torque(double magnitude_Nm, const Vec3& omega, double inertia_kg_m2, double dt_s) {
  const double w2 = norm_squared(omega);
  if (!(magnitude_Nm > 0.0) || !(w2 > 0.0)) return {};
  const double w = std::sqrt(w2);
  const double m = std::min(magnitude_Nm, inertia_kg_m2 * w / dt_s);
  return omega * (-m / w);
}

}  // namespace soilcal::core
