#include "core/rigs/soil_parameters.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "core/range_error.hpp"

namespace soilcal::core {
namespace {

Interval allowed(const ParameterInfo& i) {
  if (i.is_switch) return {'{', i.min, i.max, '}'};
  return {i.min_open ? '(' : '[', i.min, i.max, ']'};
}

bool in_range(const ParameterInfo& i, double v) {
  if (!std::isfinite(v)) return false;
  if (i.is_switch) return v == i.min || v == i.max;
  return (i.min_open ? v > i.min : v >= i.min) && v <= i.max;
}

}  // namespace

const std::vector<ParameterInfo>& parameter_table() {
  using P = SoilParameters;
  // allowed ranges are physical (or engine) limits, wider than the paper's PB levels
  static const std::vector<ParameterInfo> table = {
      {"density_kg_m3", "", 100.0, 20000.0, false, 0, 0, &P::density_kg_m3},
      {"poisson_ratio", "A", 0.0, 0.5, false, 0.3, 0.5, &P::poisson_ratio},
      {"shear_modulus_Pa", "B", 1e4, 1e11, false, 1e6, 5e6, &P::shear_modulus_Pa},
      {"soil_soil_restitution", "C", 0.0, 1.0, true, 0.1, 0.3, &P::soil_soil_restitution},
      {"soil_soil_static_friction", "D", 0.0, 10.0, false, 0.3, 0.9, &P::soil_soil_static_friction},
      {"soil_soil_rolling_friction", "E", 0.0, 1.0, false, 0.1, 0.3, &P::soil_soil_rolling_friction},
      {"soil_steel_restitution", "F", 0.0, 1.0, true, 0.1, 0.3, &P::soil_steel_restitution},
      {"soil_steel_static_friction", "G", 0.0, 10.0, false, 0.3, 0.9, &P::soil_steel_static_friction},
      {"soil_steel_rolling_friction", "H", 0.0, 1.0, false, 0.1, 0.3, &P::soil_steel_rolling_friction},
      {"jkr_surface_energy_J_m2", "I", 0.0, 100.0, false, 0.1, 1.0, &P::jkr_surface_energy_J_m2},
      {"soil_steel_surface_energy_J_m2", "", 0.0, 100.0, false, 0, 0, &P::soil_steel_surface_energy_J_m2},
      {"bonds_enabled", "", 0.0, 1.0, false, 0, 0, &P::bonds_enabled, true},
      {"bond_normal_stiffness_N_m3", "", 0.0, 1e15, false, 0, 0, &P::bond_normal_stiffness_N_m3},
      {"bond_shear_stiffness_N_m3", "", 0.0, 1e15, false, 0, 0, &P::bond_shear_stiffness_N_m3},
      {"bond_critical_normal_stress_Pa", "", 0.0, 1e12, false, 0, 0, &P::bond_critical_normal_stress_Pa},
      {"bond_critical_shear_stress_Pa", "", 0.0, 1e12, false, 0, 0, &P::bond_critical_shear_stress_Pa},
      {"bond_disk_radius_m", "", 0.0, 1.0, false, 0, 0, &P::bond_disk_radius_m},
      {"bond_contact_radius_factor", "", 1.0, 3.0, false, 0, 0, &P::bond_contact_radius_factor},
  };
  return table;
}

std::optional<ParameterInfo> find_parameter(std::string_view key) {
  for (const ParameterInfo& i : parameter_table())
    if (i.name == key || (!i.factor.empty() && i.factor == key)) return i;
  return std::nullopt;
}

void SoilParameters::validate() const {
  for (const ParameterInfo& i : parameter_table()) {
    const double v = this->*i.field;
    if (!in_range(i, v)) throw_out_of_range("parameter " + std::string(i.name), v, allowed(i));
  }
  if (!bonds()) return;
  // the bond law divides by these (contact/bond.hpp); 0 is allowed only while bonds are off
  const std::pair<const char*, double> positive[] = {{"bond_normal_stiffness_N_m3", bond_normal_stiffness_N_m3},
                                                     {"bond_shear_stiffness_N_m3", bond_shear_stiffness_N_m3},
                                                     {"bond_critical_normal_stress_Pa", bond_critical_normal_stress_Pa},
                                                     {"bond_critical_shear_stress_Pa", bond_critical_shear_stress_Pa},
                                                     {"bond_disk_radius_m", bond_disk_radius_m}};
  for (const auto& [name, v] : positive)
    if (!(v > 0.0))
      throw std::invalid_argument("parameter " + std::string(name) + " = " + format_number(v) +
                                  " must be > 0 with bonds_enabled = 1 (0 is allowed only with bonds_enabled = 0)");
}

void set_parameter(SoilParameters& p, std::string_view name, double value) {
  const auto info = find_parameter(name);
  if (!info) {
    std::string known;
    for (const ParameterInfo& i : parameter_table()) known += (known.empty() ? "" : ", ") + std::string(i.name);
    throw std::invalid_argument("unknown parameter '" + std::string(name) + "' (known: " + known + ")");
  }
  if (!in_range(*info, value)) throw_out_of_range("parameter " + std::string(info->name), value, allowed(*info));
  p.*(info->field) = value;
}

double get_parameter(const SoilParameters& p, std::string_view name) {
  const auto info = find_parameter(name);
  if (!info) throw std::invalid_argument("unknown parameter '" + std::string(name) + "'");
  return p.*(info->field);
}

SoilParameters at_pb_level(SoilParameters p, std::string_view key, double coded) {
  const auto info = find_parameter(key);
  if (!info || info->factor.empty())
    throw std::invalid_argument("'" + std::string(key) + "' is not a PB factor (A..I or its name)");
  if (!(coded >= -1.0 && coded <= 1.0))
    throw_out_of_range("coded level of " + std::string(info->name), coded, {'[', -1, 1, ']'});
  const double mid = 0.5 * (info->pb_low + info->pb_high), half = 0.5 * (info->pb_high - info->pb_low);
  p.*(info->field) = mid + coded * half;
  return p;
}

SoilParameters pb_center() {
  SoilParameters p;
  for (const ParameterInfo& i : parameter_table())
    if (!i.factor.empty()) p.*(i.field) = 0.5 * (i.pb_low + i.pb_high);
  return p;
}

Material steel_65mn() { return {"65Mn", 2.06e11, 0.3, 7850.0}; }

Material soil_material(const SoilParameters& p) {
  const double nu = std::min(p.poisson_ratio, 0.499);  // engine: nu < 0.5
  return {"soil", 2.0 * p.shear_modulus_Pa * (1.0 + p.poisson_ratio), nu, p.density_kg_m3};
}

PairProperties soil_soil_properties(const SoilParameters& p, double scale) {
  PairProperties q;
  q.restitution = p.soil_soil_restitution;
  q.sliding_friction = p.soil_soil_static_friction;
  q.rolling_friction = p.soil_soil_rolling_friction;
  q.surface_energy_J_m2 = p.jkr_surface_energy_J_m2 * scale;
  return q;
}

PairProperties soil_steel_properties(const SoilParameters& p, double scale) {
  PairProperties q;
  q.restitution = p.soil_steel_restitution;
  q.sliding_friction = p.soil_steel_static_friction;
  q.rolling_friction = p.soil_steel_rolling_friction;
  q.surface_energy_J_m2 = p.soil_steel_surface_energy_J_m2 * scale;
  return q;
}

}  // namespace soilcal::core
