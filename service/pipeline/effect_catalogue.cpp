#include "service/pipeline/effect_catalogue.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace soilcal::service {
using nlohmann::json;

namespace {

const std::vector<EffectCandidate>& catalogue() {
  // Probes span the physical bounds; sliding friction gets one near its knee: the quick preset's
  // shear strength is flat in friction above ~0.2 (0.2, 0.734: 134 kPa at 300 kPa) and falls
  // below it (0.05: 79 kPa).
  static const std::vector<EffectCandidate> c{
      {.name = "bonds",
       .parameter = "bond_critical_normal_stress_Pa",
       .description = "Hertz-Mindlin bonds on top of JKR (Liu et al. 2023, Eqs. 11-13), critical normal = shear stress",
       .lower = 0.0,
       .upper = 4e5,
       .probes = {0.0, 1e5, 4e5},
       .switch_parameter = "bonds_enabled",
       .mirrored = {"bond_critical_shear_stress_Pa"},
       .companions = {{"bond_normal_stiffness_N_m3", bond_candidate_stiffness_N_m3},
                      {"bond_shear_stiffness_N_m3", bond_candidate_stiffness_N_m3},
                      {"bond_disk_radius_m", bond_candidate_disk_radius_m}},
       .multiplicative = true,
       .design_floor = 4e3},
      {.name = "surface_energy",
       .parameter = "jkr_surface_energy_J_m2",
       .description = "more (or less) JKR surface energy",
       .log_scale = true,
       .lower = 0.1,
       .upper = 1.0,
       .probes = {0.1, 1.0},
       .multiplicative = true,
       .design_floor = 0.1},
      {.name = "sliding_friction",
       .parameter = "soil_soil_static_friction",
       .description = "soil-soil sliding friction",
       .lower = 0.05,
       .upper = 1.0,
       .probes = {0.05, 0.15, 1.0}},
      {.name = "rolling_friction",
       .parameter = "soil_soil_rolling_friction",
       .description = "soil-soil rolling friction",
       .lower = 0.05,
       .upper = 0.3,
       .probes = {0.05, 0.3}},
      {.name = "shear_modulus",
       .parameter = "shear_modulus_Pa",
       .description = "shear modulus (and with it the time step)",
       .log_scale = true,
       .lower = 1e6,
       .upper = 1e8,
       .multiplicative = true,
       .design_floor = 1e6},
  };
  return c;
}

}  // namespace

std::vector<std::string> effect_candidate_names() {
  std::vector<std::string> n;
  for (const auto& c : catalogue()) n.push_back(c.name);
  return n;
}

const EffectCandidate& effect_candidate(const std::string& name) {
  for (const auto& c : catalogue())
    if (c.name == name) return c;
  throw std::invalid_argument("unknown effect candidate '" + name + "'");
}

double EffectCandidate::value_in(const json& p) const {
  if (!switch_parameter.empty()) return p.value(switch_parameter, 0.0) > 0.5 ? p.value(parameter, 0.0) : 0.0;
  return p.at(parameter).get<double>();
}

std::vector<double> EffectCandidate::signature_values(const json& base) const {
  const double b = value_in(base);
  std::vector<double> v = probes;
  if (v.empty()) v = {std::max(lower, b / 3), std::min(upper, 3 * b)};
  v.push_back(b);
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end(),
                      [](double x, double y) { return std::abs(x - y) <= 1e-12 * std::max(1.0, std::abs(x)); }),
          v.end());
  return v;
}

json EffectCandidate::apply(json p, double value) const {
  if (switch_parameter.empty()) {
    p[parameter] = value;
    return p;
  }
  if (value <= 0) {
    p[switch_parameter] = 0.0;
    return p;
  }
  p[switch_parameter] = 1.0;
  p[parameter] = value;
  for (const auto& m : mirrored) p[m] = value;
  for (const auto& [k, v] : companions) p[k] = v;
  return p;
}

}  // namespace soilcal::service
