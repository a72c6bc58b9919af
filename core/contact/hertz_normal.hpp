#pragma once
/// Hertz normal force (Hertz 1882), the normal part of EDEM's Hertz-Mindlin.

#include <cmath>

#include "core/contact/contact_types.hpp"

namespace soilcal::core {

/// Per-pair constants of the Hertz normal force.
struct HertzNormalParams {
  double effective_youngs_modulus_Pa = 0.0;  ///< E* (Liu et al. 2023, Eq. 6)
};

/// F_n = 4/3 E* sqrt(R*) delta^(3/2) for delta > 0, else no contact.
[[gnu::always_inline]] inline NormalResult hertz_normal(const HertzNormalParams& p, const ContactGeometry& g) {
  NormalResult r;
  const double e_star = p.effective_youngs_modulus_Pa;  // read before the branch: a batch loop vectorises
  if (g.overlap_m <= 0.0) return r;
  // Hertz: contact radius a = sqrt(R* delta); F = 4/3 E* a^3 / R* = 4/3 E* a delta
  const double a = std::sqrt(g.effective_radius_m * g.overlap_m);
  r.in_contact = true;
  r.contact_radius_m = a;
  r.secant_stiffness_N_m = (4.0 / 3.0) * e_star * a;
  r.force_N = r.secant_stiffness_N_m * g.overlap_m;
  r.repulsive_N = r.force_N;
  return r;
}

/// Elastic energy stored in a Hertz contact: 8/15 E* sqrt(R*) delta^(5/2) = 2/5 F delta.
inline double hertz_elastic_energy_J(const HertzNormalParams& p, const ContactGeometry& g) {
  if (g.overlap_m <= 0.0) return 0.0;
  return 0.4 * hertz_normal(p, g).force_N * g.overlap_m;
}

}  // namespace soilcal::core
