#pragma once
/// Mindlin tangential spring with Coulomb limit (Liu et al. 2023, Eq. 3, as EDEM and LIGGGHTS do it).
/// The spring is the accumulated tangential displacement xi (history), rotated each step into
/// the current tangent plane (keeping its length) and advanced by v_t dt;
///   F_t = -k_t xi - c_t v_t,   k_t = S_t = 8 G* a.
/// If the elastic part exceeds mu_s |F_n,repulsive| the spring is shortened to the limit and
/// the force is the limit (no damping while sliding, as LIGGGHTS).

#include <cmath>

#include "core/contact/tangent_plane.hpp"
#include "core/vec3.hpp"

namespace soilcal::core {

struct TangentialResult {
  Vec3 force_N{};  ///< tangential force on body i
  Vec3 shear_m{};  ///< updated spring displacement (history)
  bool sliding = false;
};

/// @param n unit normal from i to j, @param v_t tangential relative velocity of i's contact point
/// with respect to j's, @param shear_m previous spring, @param k_t stiffness N/m, @param c_t damping
/// N s/m, @param friction_limit_N mu_s |F_n repulsive|.
[[gnu::always_inline]] inline TangentialResult mindlin_tangential(const Vec3& n, const Vec3& v_t, const Vec3& shear_m,
                                                                  double k_t, double c_t, double friction_limit_N,
                                                                  double dt_s) {
  TangentialResult r;
  Vec3 xi = rotate_into_tangent_plane(shear_m, n);  // tangent_plane.hpp
  xi += v_t * dt_s;
  const Vec3 elastic = -k_t * xi;
  const double e2 = norm_squared(elastic);
  // compare squares first: one root only when sliding
  if (e2 > friction_limit_N * friction_limit_N) {
    const double scale = e2 > 0.0 ? friction_limit_N / std::sqrt(e2) : 0.0;
    r.force_N = elastic * scale;
    r.shear_m = xi * scale;
    r.sliding = true;
  } else {
    r.force_N = elastic - c_t * v_t;
    r.shear_m = xi;
  }
  return r;
}

}  // namespace soilcal::core
