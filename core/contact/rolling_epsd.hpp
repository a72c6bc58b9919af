#pragma once
/// Elastic-plastic spring-dashpot rolling resistance, type C of Ai et al. (2011), as LIGGGHTS'
/// `rolling_friction epsd2`:
///   k_r = 2.25 k_n mu_r^2 R_r^2           (k_n the normal secant stiffness 4/3 E* a)
///   M_k <- rotate(M_k) - k_r omega_r dt,  |M_k| <= M_m = mu_r R_r |F_n,repulsive|
///   M_d = -eta_r 2 sqrt(I_r k_r) omega_r  (only below the limit; eta_r = 0 is epsd2)
/// omega_r = (omega_i - omega_j) minus its normal component; R_r = R*. Torque on i is M, on j -M.

#include <cmath>

#include "core/contact/tangent_plane.hpp"
#include "core/vec3.hpp"

namespace soilcal::core {

struct RollingResult {
  Vec3 torque_Nm{};  ///< torque on body i (spring + damper)
  Vec3 spring_Nm{};  ///< updated spring torque (history)
};

[[gnu::always_inline]] inline RollingResult rolling_epsd(const Vec3& n, const Vec3& omega_rel, const Vec3& spring_Nm,
                                                         double rolling_friction, double rolling_radius_m,
                                                         double secant_stiffness_N_m, double repulsive_N,
                                                         double damping_ratio, double rolling_inertia_kg_m2,
                                                         double dt_s) {
  RollingResult r;
  const Vec3 w_r = omega_rel - dot(omega_rel, n) * n;
  // Ai et al. 2011 Eq. 10
  const double k_r =
      2.25 * secant_stiffness_N_m * rolling_friction * rolling_friction * rolling_radius_m * rolling_radius_m;
  Vec3 m = rotate_into_tangent_plane(spring_Nm, n);  // tangent_plane.hpp
  m -= (k_r * dt_s) * w_r;
  const double limit = rolling_friction * rolling_radius_m * repulsive_N;
  const double m2 = norm_squared(m);
  if (m2 > limit * limit) {
    m *= limit / std::sqrt(m2);  // full mobilisation: plastic, no damping
    r.torque_Nm = m;
  } else {
    // Ai et al. 2011 Eq. 12: C_r = eta_r 2 sqrt(I_r k_r)
    r.torque_Nm = m - (damping_ratio * 2.0 * std::sqrt(rolling_inertia_kg_m2 * k_r)) * w_r;
  }
  r.spring_Nm = m;
  return r;
}

}  // namespace soilcal::core
