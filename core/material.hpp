#pragma once
/// Materials, material-pair interaction properties and the mixing rules of Liu et al. 2023, Eqs. 6-7.

#include <string>

namespace soilcal::core {

/// Bulk properties of one material (soil, steel, ...). SI units.
struct Material {
  std::string name;                ///< label used in error messages
  double youngs_modulus_Pa = 0.0;  ///< E, > 0
  double poisson_ratio = 0.0;      ///< nu, in (-1, 0.5)
  double density_kg_m3 = 0.0;      ///< rho, > 0
};

/// Interaction properties of one material pair (soil-soil, soil-wall), as EDEM tabulates them.
struct PairProperties {
  double restitution = 0.5;            ///< coefficient of restitution e, in (0, 1]
  double sliding_friction = 0.5;       ///< static friction mu_s, >= 0
  double rolling_friction = 0.0;       ///< rolling friction mu_r, >= 0
  double surface_energy_J_m2 = 0.0;    ///< JKR surface energy gamma of Liu et al. 2023, Eq. 1, >= 0
  double rolling_damping_ratio = 0.0;  ///< EPSD viscous rolling damping ratio eta_r, in [0, 1] (0 as LIGGGHTS epsd2)
};

/// Throws std::invalid_argument naming the field and its allowed range.
void validate(const Material& m);
/// Throws std::invalid_argument naming the field and its allowed range; `pair_name` prefixes it.
void validate(const PairProperties& p, const std::string& pair_name);

/// Shear modulus of an isotropic material, G = E / (2 (1 + nu)).
double shear_modulus_Pa(const Material& m);

/// Effective Young's modulus E* (Liu et al. 2023, Eq. 6, each material with its own nu):
/// 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2.
double effective_youngs_modulus_Pa(const Material& a, const Material& b);

/// Effective shear modulus G* of Mindlin's tangential stiffness (as EDEM and LIGGGHTS):
/// 1/G* = 2 (2 - nu1)(1 + nu1)/E1 + 2 (2 - nu2)(1 + nu2)/E2.
double effective_shear_modulus_Pa(const Material& a, const Material& b);

/// Effective radius R* (Liu et al. 2023, Eq. 7): 1/R* = 1/R1 + 1/R2. A wall is R2 = infinity.
double effective_radius_m(double radius1_m, double radius2_m);

/// Effective mass m* = m1 m2 / (m1 + m2). A wall or a fixed particle is m2 = infinity.
double effective_mass_kg(double mass1_kg, double mass2_kg);

/// Damping ratio of the restitution model (EDEM, LIGGGHTS): beta = ln e / sqrt(ln^2 e + pi^2),
/// in [-1, 0); beta = 0 for e = 1.
double damping_beta(double restitution);

}  // namespace soilcal::core
