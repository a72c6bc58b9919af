#pragma once
/// The catalogue of candidate effects a validation residual may come from (issue 6, step 3):
/// each is a model change with one parameter, its physical bounds and the values at which its
/// signature is simulated. The paper added bonds and corrected surface energy and the shear
/// modulus / time step (Sec. 3.5); friction and rolling friction are the usual suspects.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace soilcal::service {

struct EffectCandidate {
  std::string name;        ///< bonds, surface_energy, sliding_friction, rolling_friction, shear_modulus
  std::string parameter;   ///< the varied parameter (paper_tables.json name)
  std::string description;
  bool log_scale = false;  ///< interpolate and design in log(value)
  double lower = 0, upper = 0;  ///< physical bounds of the parameter
  /// The signature's parameter values for a base parameter set: ascending, the base value
  /// (for bonds: 0 = no bonds) among them.
  std::vector<double> signature_values(const nlohmann::json& base) const;
  /// The base parameter set with this effect at `value` (bonds: switched on, both critical
  /// stresses = value, the catalogue stiffness; value 0 switches them off).
  nlohmann::json apply(nlohmann::json base, double value) const;
  /// The parameter's value in a set (bonds: 0 when switched off).
  double value_in(const nlohmann::json& params) const;
};

/// Names in catalogue order.
std::vector<std::string> effect_candidate_names();
/// Throws std::invalid_argument for an unknown name.
const EffectCandidate& effect_candidate(const std::string& name);

/// Bond normal and shear stiffness per unit area used by the bonds candidate. The paper's 1e5
/// N/m^3 (Table 6) gives bonds ~1e-4 as stiff as the Hertz contacts, so they stretch centimetres
/// before breaking and add no strength to a 6 mm shear; 5e7 N/m^3 lets a bond of the quick preset
/// break at ~0.1 mm (a few % of a diameter) and keeps sqrt(m/k_bond) above 5 time steps.
inline constexpr double bond_candidate_stiffness_N_m3 = 5e7;

}  // namespace soilcal::service
