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
      {"bonds", "bond_critical_normal_stress_Pa",
       "Hertz-Mindlin bonds on top of JKR (paper Eqs. 11-13), critical normal = shear stress", false, 0.0, 4e5,
       {0.0, 1e5, 4e5}},
      {"surface_energy", "jkr_surface_energy_J_m2", "more (or less) JKR surface energy", true, 0.1, 1.0, {0.1, 1.0}},
      {"sliding_friction", "soil_soil_static_friction", "soil-soil sliding friction", false, 0.05, 1.0, {0.05, 0.15, 1.0}},
      {"rolling_friction", "soil_soil_rolling_friction", "soil-soil rolling friction", false, 0.05, 0.3, {0.05, 0.3}},
      {"shear_modulus", "shear_modulus_Pa", "shear modulus (and with it the time step)", true, 1e6, 1e8, {}},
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
  if (name == "bonds") return p.value("bonds_enabled", 0.0) > 0.5 ? p.value(parameter, 0.0) : 0.0;
  return p.at(parameter).get<double>();
}

std::vector<double> EffectCandidate::signature_values(const json& base) const {
  const double b = value_in(base);
  std::vector<double> v = probes;
  if (v.empty()) v = {std::max(lower, b / 3), std::min(upper, 3 * b)};
  v.push_back(b);
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end(), [](double x, double y) { return std::abs(x - y) <= 1e-12 * std::max(1.0, std::abs(x)); }),
          v.end());
  return v;
}

json EffectCandidate::apply(json p, double value) const {
  if (name != "bonds") {
    p[parameter] = value;
    return p;
  }
  if (value <= 0) {
    p["bonds_enabled"] = 0.0;
    return p;
  }
  p["bonds_enabled"] = 1.0;
  p["bond_critical_normal_stress_Pa"] = value;
  p["bond_critical_shear_stress_Pa"] = value;
  p["bond_normal_stiffness_N_m3"] = bond_candidate_stiffness_N_m3;
  p["bond_shear_stiffness_N_m3"] = bond_candidate_stiffness_N_m3;
  p["bond_disk_radius_m"] = bond_candidate_disk_radius_m;
  return p;
}

}  // namespace soilcal::service
