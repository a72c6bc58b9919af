#pragma once
/// Critical time steps of a DEM simulation.

namespace soilcal::core {

/// Rayleigh time step (Liu et al. 2023, Eq. 14): the period of a Rayleigh surface wave crossing a particle,
/// T_r = pi R sqrt(rho/G) / (0.1631 nu + 0.8766).
/// @param radius_m particle radius, @param density_kg_m3, @param shear_modulus_Pa, @param poisson_ratio
double rayleigh_time_step_s(double radius_m, double density_kg_m3, double shear_modulus_Pa, double poisson_ratio);

/// Duration of an undamped Hertz collision (Hertz 1882; Johnson 1985 Eq. 11.24):
/// t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5), v the normal approach speed.
double hertz_contact_time_s(double effective_mass_kg, double effective_radius_m, double effective_youngs_modulus_Pa,
                            double approach_speed_m_s);

}  // namespace soilcal::core
