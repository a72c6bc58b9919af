#include "core/time_step.hpp"

#include <cmath>
#include <numbers>

namespace soilcal::core {

double rayleigh_time_step_s(double radius_m, double density_kg_m3, double shear_modulus_Pa, double poisson_ratio) {
  // Liu et al. 2023, Eq. 14
  return std::numbers::pi * radius_m * std::sqrt(density_kg_m3 / shear_modulus_Pa) / (0.1631 * poisson_ratio + 0.8766);
}

double hertz_contact_time_s(double effective_mass_kg, double effective_radius_m, double effective_youngs_modulus_Pa,
                            double approach_speed_m_s) {
  // Johnson 1985 Eq. 11.24: t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5)
  const double e = effective_youngs_modulus_Pa;
  return 2.868 *
         std::pow(effective_mass_kg * effective_mass_kg / (effective_radius_m * e * e * approach_speed_m_s), 0.2);
}

}  // namespace soilcal::core
