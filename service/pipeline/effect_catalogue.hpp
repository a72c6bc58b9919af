#pragma once
/// The catalogue of candidate effects a validation residual may come from (issue 6, step 3):
/// each is a model change with one parameter, its physical bounds and the values at which its
/// signature is simulated. The paper added bonds and corrected surface energy and the shear
/// modulus / time step (Sec. 3.5); friction and rolling friction are the usual suspects.

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace soilcal::service {

struct EffectCandidate {
  std::string name{};       ///< bonds, surface_energy, sliding_friction, rolling_friction, shear_modulus
  std::string parameter{};  ///< the varied parameter (paper_tables.json name)
  std::string description{};
  bool log_scale = false;       ///< interpolate and design in log(value)
  double lower = 0, upper = 0;  ///< physical bounds of the parameter
  /// Values simulated besides the base value; empty: base / 3 and 3 x base (log scale).
  std::vector<double> probes{};
  /// A model part the effect switches on (e.g. bonds_enabled): value 0 means the part is off,
  /// and the value is read as 0 from a set where it is off. Empty: the parameter is always there.
  std::string switch_parameter{};
  /// Parameters set to the effect's value too (the bonds' critical shear stress = normal).
  std::vector<std::string> mirrored{};
  /// Parameters the catalogue fixes when the effect is switched on (the bond geometry).
  std::map<std::string, double> companions{};
  /// The recalibration steps by factors (0.7, 1, 1.4 x) rather than by a tenth of the range:
  /// for log-scale parameters and for one that starts from 0.
  bool multiplicative = false;
  double design_floor = 0;  ///< lowest centre of a multiplicative recalibration design

  /// The signature's parameter values for a base parameter set: ascending, the base value
  /// (0 for a switched-off effect) among them.
  std::vector<double> signature_values(const nlohmann::json& base) const;
  /// The base parameter set with this effect at `value` (a switched effect: on, its mirrored
  /// parameters at `value`, its companions set; value 0 switches it off).
  nlohmann::json apply(nlohmann::json base, double value) const;
  /// The parameter's value in a set (0 when its switch is off).
  double value_in(const nlohmann::json& params) const;
};

/// Names in catalogue order.
std::vector<std::string> effect_candidate_names();
/// Throws std::invalid_argument for an unknown name.
const EffectCandidate& effect_candidate(const std::string& name);

/// The bonds candidate's fixed bond geometry and stiffness; its parameter is the critical stress.
/// Liu et al. 2023's Table 6 bonds (S = 1e5 N/m^3, R_b = 5 mm on 1.5 mm particles) are ~1e-4 as stiff
/// as the Hertz contacts: they stretch centimetres before breaking, so in a 6 mm shear their
/// strength never matters (measured: critical stresses 1.5e4 and 6e4 Pa give the same envelope).
/// A disk of 1 mm (2/3 of the paper's particle radius, scaled with the preset's particles) with
/// S = 4e8 N/m^3 breaks at sigma_max / S ~ 0.5 mm of stretch for 2e5 Pa, and keeps sqrt(m/k) above
/// the engine's 5 time steps at every normal stress of the quick preset (at 1e9 the rig would have
/// to shorten its step below the preset's).
/// Measured on the quick preset (seed 1, peak at 100 / 300 kPa): no bonds 47.8 / 133.5 kPa;
/// 5e4 Pa 52.1 / 134.8 (98 % of 2,100-2,400 bonds break); 2e5 Pa 59.0 / 156.3 (42-56 % break).
inline constexpr double bond_candidate_stiffness_N_m3 = 4e8;
inline constexpr double bond_candidate_disk_radius_m = 1e-3;

}  // namespace soilcal::service
