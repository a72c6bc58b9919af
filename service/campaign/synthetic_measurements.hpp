#pragma once
/// "Measured" data made by the engine itself (issue 6): a base parameter set with effects the
/// campaign is not told about, simulated on both tests, plus measurement noise. Each direct shear
/// specimen is its own simulation (its own seed: real specimen-to-specimen scatter) with Gaussian
/// gauge noise added; the AoR replicates are simulations too. `soilcal synth` prints the result
/// in the format of POST /api/campaigns/{id}/measurements.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace soilcal::service {

struct SynthSpec {
  std::string preset = "quick";
  nlohmann::json base_parameters = nlohmann::json::object();  ///< missing names: Table 6
  /// Hidden effects: an effect candidate ("bonds" -> critical stress in Pa, "sliding_friction",
  /// ...) or any parameter name, with its value.
  std::vector<std::pair<std::string, double>> hidden;
  std::vector<double> normal_stress_kPa{50, 100, 200, 300};
  int specimens = 3;           ///< per normal stress, [1, 10]
  double noise_kPa = 2.0;      ///< sd of the gauge noise on each strength, [0, 100]
  int aor_replicates = 3;      ///< [0, 20]
  double aor_noise_deg = 0.0;  ///< sd of the reading noise on each AoR, [0, 10]
  std::uint64_t seed = 1;
  int threads = 1;                   ///< simulations run at once, [1, 64]
  std::string shear_rig = "preset";  ///< the direct shear rig: "preset" or "fine" (core::ShearResolution)
  /// Throws std::invalid_argument naming the field and its allowed range.
  void validate() const;
};

struct SynthResult {
  nlohmann::json measurements;  ///< {"angle_of_repose": {...}, "direct_shear": [...]}
  nlohmann::json truth;         ///< the parameter set used and the hidden effects
  nlohmann::json simulated;     ///< noise-free simulated values, for reference
};

/// Runs the simulations; throws std::runtime_error naming the run that failed.
SynthResult synthesize(const SynthSpec& spec);

/// Parses "bonds=2.5e4,soil_soil_static_friction=0.5" (or "none"); throws std::invalid_argument.
std::vector<std::pair<std::string, double>> parse_hidden_effects(const std::string& text);

}  // namespace soilcal::service
