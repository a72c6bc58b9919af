#pragma once
/// Physical test data posted for a campaign: angle-of-repose replicates and direct-shear
/// strengths at each normal stress (the paper's DS test: 3 specimens at 50, 100, 200, 300 kPa).

#include <nlohmann/json.hpp>
#include <variant>
#include <vector>

#include "service/campaign/campaign_spec.hpp"

namespace soilcal::service {

struct ShearLevel {
  double normal_stress_kPa = 0;
  std::vector<double> shear_strength_kPa;  ///< one per specimen
};

struct Measurements {
  std::vector<double> aor_deg;  ///< replicates of the static AoR (may be empty)
  std::vector<ShearLevel> direct_shear;
};

/// {"angle_of_repose": {"replicates_deg": [..]}, "direct_shear": [{"normal_stress_kPa": 50,
///  "shear_strength_kPa": [..]}, ...]}; every problem named with its field and allowed range.
std::variant<Measurements, std::vector<FieldError>> parse_measurements(const nlohmann::json& body);

/// The normalised document with summaries (mean, sd, n per test and level).
nlohmann::json to_json(const Measurements& m);

/// Measurements from stored normalised documents (test name -> to_json part), as the store's
/// measurements() returns them.
Measurements measurements_from_documents(const std::vector<std::pair<std::string, std::string>>& documents);

}  // namespace soilcal::service
