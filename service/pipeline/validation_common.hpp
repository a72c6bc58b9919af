#pragma once
/// What the four validation stages share: the tests their points run, their seeds, the
/// responses of their runs, and the envelope comparison with the measured specimens.

#include <map>
#include <vector>

#include "service/pipeline/stages.hpp"

namespace soilcal::service::validation {

nlohmann::json shear_test(const CampaignSpec& spec, double sigma_kPa);
nlohmann::json aor_test(const CampaignSpec& spec);
store::NewPoint point(const nlohmann::json& coded, const ParameterSet& params, std::vector<std::int64_t> seeds,
                      const nlohmann::json& test);
/// Seeds of the shear runs at level `level`, and of the AoR runs: the same in every validation
/// stage (common random numbers), so a stage's first seeds are the ds stage's (the cache serves them).
std::int64_t shear_seed(const CampaignSpec& spec, std::size_t level, int replicate);
std::int64_t aor_seed(const CampaignSpec& spec, int replicate);
std::vector<std::int64_t> shear_seeds(const CampaignSpec& spec, std::size_t level, int n);
std::vector<std::int64_t> aor_seeds(const CampaignSpec& spec, int n);

/// Finished shear runs by level index and AoR runs (level -1) among `runs` whose coded point
/// matches `select`.
struct Responses {
  std::map<int, std::vector<double>> shear;
  std::vector<double> aor;
  /// The first replicate at each level, in level order (empty when a level is missing).
  std::vector<double> first_shear(std::size_t levels) const;
};
template <class Select>
Responses responses(const Runs& runs, Select select) {
  Responses r;
  for (const auto& run : runs) {
    if (!finished_ok(run)) continue;
    const nlohmann::json coded = nlohmann::json::parse(run.coded_json);
    if (!select(coded)) continue;
    const int level = coded.value("level", -1);
    if (level < 0) r.aor.push_back(*run.response);
    else r.shear[level].push_back(*run.response);
  }
  return r;
}
inline Responses all_responses(const Runs& runs) {
  return responses(runs, [](const nlohmann::json&) { return true; });
}
/// Values equal to 1e-12 relative (the coded JSON round-trips doubles, this guards the rest).
bool same_value(double a, double b);

/// The simulated strengths at the ds design's levels and their comparison with the measured ones.
struct ShearComparison {
  doe::EnvelopeComparison comparison;
  std::vector<doe::StrengthObservation> simulated;
};
ShearComparison compare(const CampaignSpec& spec, const ShearValidationDesign& ds, const Responses& r);

/// Standard error of each level's residual; never 0 (a level without scatter gets 1 % of its mean).
std::vector<double> level_errors(const doe::EnvelopeComparison& comparison);
/// The measured AoR sd the effect fits work with: never below 0.1 deg.
double aor_sd_floor(const SampleStats& target);

}  // namespace soilcal::service::validation
