#pragma once
/// Restitution-based viscous damping of EDEM's Hertz-Mindlin (Liu et al. 2023, Eqs. 4-5):
///   F_d = 2 sqrt(5/6) beta sqrt(S m*) v,   beta = ln e / sqrt(ln^2 e + pi^2)  (< 0),
/// with S_n = 2 E* a (normal) and S_t = 8 G* a (tangential), a the contact radius
/// (a = sqrt(R* delta) for Hertz). For Hertz this gives exactly the restitution e, independent of
/// the impact speed (checked in tests/core).

#include <cmath>

namespace soilcal::core {

/// Per-pair constant k_d = -2 sqrt(5/6) beta sqrt(2 E*) (normal) or sqrt(8 G*) (tangential), so
/// that the damping coefficient is c = k_d sqrt(a m*) in N s/m (the force -c v opposes the velocity).
/// Chosen once per material pair.
inline double damping_factor(double beta, double modulus_times_factor_Pa) {
  // Liu et al. 2023, Eqs. 4-5: 2 sqrt(5/6) |beta| sqrt(S m*), S = (2 E* or 8 G*) a
  return -2.0 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(modulus_times_factor_Pa);
}

}  // namespace soilcal::core
