#include "core/material.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "core/range_error.hpp"

namespace soilcal::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

[[noreturn]] void fail(const std::string& where, const std::string& field, double value, const Interval& range) {
  throw_out_of_range(where + "." + field, value, range);
}

}  // namespace

void validate(const Material& m) {
  const std::string where = "material '" + m.name + "'";
  if (!(m.youngs_modulus_Pa > 0.0) || !std::isfinite(m.youngs_modulus_Pa))
    fail(where, "youngs_modulus_Pa", m.youngs_modulus_Pa, {'(', 0, kInf, ')'});
  if (!(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5))
    fail(where, "poisson_ratio", m.poisson_ratio, {'(', -1, 0.5, ')'});
  if (!(m.density_kg_m3 > 0.0) || !std::isfinite(m.density_kg_m3))
    fail(where, "density_kg_m3", m.density_kg_m3, {'(', 0, kInf, ')'});
}

void validate(const PairProperties& p, const std::string& pair_name) {
  const std::string where = "pair '" + pair_name + "'";
  if (!(p.restitution > 0.0 && p.restitution <= 1.0)) fail(where, "restitution", p.restitution, {'(', 0, 1, ']'});
  if (!(p.sliding_friction >= 0.0) || !std::isfinite(p.sliding_friction))
    fail(where, "sliding_friction", p.sliding_friction, {'[', 0, kInf, ')'});
  if (!(p.rolling_friction >= 0.0) || !std::isfinite(p.rolling_friction))
    fail(where, "rolling_friction", p.rolling_friction, {'[', 0, kInf, ')'});
  if (!(p.surface_energy_J_m2 >= 0.0) || !std::isfinite(p.surface_energy_J_m2))
    fail(where, "surface_energy_J_m2", p.surface_energy_J_m2, {'[', 0, kInf, ')'});
  if (!(p.rolling_damping_ratio >= 0.0 && p.rolling_damping_ratio <= 1.0))
    fail(where, "rolling_damping_ratio", p.rolling_damping_ratio, {'[', 0, 1, ']'});
}

double shear_modulus_Pa(const Material& m) { return m.youngs_modulus_Pa / (2.0 * (1.0 + m.poisson_ratio)); }

double effective_youngs_modulus_Pa(const Material& a, const Material& b) {
  // Liu et al. 2023, Eq. 6
  const double inv = (1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus_Pa +
                     (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus_Pa;
  return 1.0 / inv;
}

double effective_shear_modulus_Pa(const Material& a, const Material& b) {
  // Mindlin 1949 with G = E/(2(1+nu)): 1/G* = (2-nu1)/G1 + (2-nu2)/G2
  const double inv = 2.0 * (2.0 - a.poisson_ratio) * (1.0 + a.poisson_ratio) / a.youngs_modulus_Pa +
                     2.0 * (2.0 - b.poisson_ratio) * (1.0 + b.poisson_ratio) / b.youngs_modulus_Pa;
  return 1.0 / inv;
}

double effective_radius_m(double radius1_m, double radius2_m) {
  // Liu et al. 2023, Eq. 7 (1/inf = 0 handles walls)
  return 1.0 / (1.0 / radius1_m + 1.0 / radius2_m);
}

double effective_mass_kg(double mass1_kg, double mass2_kg) {
  if (std::isinf(mass2_kg)) return mass1_kg;
  if (std::isinf(mass1_kg)) return mass2_kg;
  return mass1_kg * mass2_kg / (mass1_kg + mass2_kg);
}

double damping_beta(double restitution) {
  if (restitution >= 1.0) return 0.0;
  // EDEM / LIGGGHTS: beta = ln e / sqrt(ln^2 e + pi^2)
  const double l = std::log(restitution);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

}  // namespace soilcal::core
