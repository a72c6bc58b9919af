#pragma once
/// What the four validation stages share: the tests their points run, their seeds, the
/// responses of their runs, and the envelope comparison with the measured specimens.

#include <map>
#include <string>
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
/// The most seeds the validation stages give one observable: an AoR, a normal stress.
inline constexpr int kMaxAorSeeds = 20;
inline constexpr int kMaxShearSeeds = 10;
/// AoR seeds of the calibrated set in the ds stage: plan.validate.aor_replicates, more when the
/// measured AoR specimens are many (doe::simulated_seeds_for: Welch's t keeps its size), at most
/// kMaxAorSeeds.
int base_aor_seeds(const CampaignSpec& spec, std::size_t specimens);

/// Finished shear runs by level index and AoR runs (level -1) among `runs` whose coded point
/// matches `select`.
struct Responses {
  std::map<int, std::vector<double>> shear;
  std::vector<double> aor;
  /// The mean over the replicates at each level, in level order (empty when a level is missing).
  std::vector<double> mean_shear(std::size_t levels) const;
  double mean_aor() const;  ///< NaN without an AoR run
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

/// The names of the measured tests in the residual check and the evidence (doe/residual_check.hpp).
inline constexpr const char* kShearTest = "direct_shear";
inline constexpr const char* kAorTest = "aor";

/// The validation's observables: each measured normal stress in level order, then the AoR; the
/// simulated side from `shear` (responses by level index) and `aor`. The shear levels' sds are
/// pooled over the levels (measured and simulated apart, with their degrees of freedom). A level
/// or AoR that cannot be tested (fewer than 2 specimens, no scatter measured, no finished run) is
/// left out and named in `left_out`.
struct ObservableSet {
  std::vector<doe::Observable> observables;
  std::vector<int> level;  ///< per observable: the level index, -1 for the AoR
  std::vector<std::string> left_out;
};
ObservableSet observables(const ShearValidationDesign& ds, const std::map<int, std::vector<double>>& shear,
                          const SampleStats& aor);
/// The ds stage's observables: its simulated points and the calibrated set's AoR.
ObservableSet observables(const ShearValidation& ds);
/// Agreement of a checked set within plan.validate's tolerances: the AoR's in deg, a shear level's
/// as a fraction of its measured strength.
doe::AgreementCheck agreement(const CampaignSpec& spec, const ObservableSet& set, const doe::ResidualCheck& check);
/// The responses of `r` on each observable of `set` (level replicates, or the AoR's).
std::vector<std::vector<double>> replicates_on(const ObservableSet& set, const Responses& r);
/// One line: each test's p, which fail, the joint p.
std::string residual_summary(const doe::ResidualCheck& check);
/// "aor agrees; direct_shear undetermined: at 50 kPa the residual's 90 % interval [-4.1, 9.3] kPa
/// exceeds +- 6.0 (its SE 3.2 would need <= 1.1)".
std::string agreement_summary(const doe::AgreementCheck& check);

/// Seeds no earlier stage used (the confirmation's: a set is not confirmed on the seeds it was
/// fitted on): keyed by the stage's seed key, the AoR as point `levels`.
std::vector<std::int64_t> fresh_seeds(const CampaignSpec& spec, StageKind stage, int point, int n);

/// Standard error of each level's residual; never 0 (a level without scatter gets 1 % of its mean).
std::vector<double> level_errors(const doe::EnvelopeComparison& comparison);
/// The measured AoR sd the effect fits work with: never below 0.1 deg.
double aor_sd_floor(const SampleStats& target);

}  // namespace soilcal::service::validation
