// Stage 4: verification of a solution by replicate simulations against the measured response
// (Liu et al. 2023, Sec. 3.3: 44.034 +- 0.911 simulated against 44.32 +- 2.001 measured).
#include <cmath>

#include "doe/hypothesis_tests.hpp"
#include "service/pipeline/stages.hpp"

namespace soilcal::service {

StagePlan plan_verification(const CampaignSpec& spec, const SurfaceAnalysis& surface, int attempt) {
  return plan_verification(spec, surface.solutions.at(static_cast<std::size_t>(attempt - 1)), attempt);
}

StagePlan plan_verification(const CampaignSpec& spec, const TargetSolution& s, int attempt) {
  const StageId id{StageKind::verification, attempt};
  StagePlan plan{id, VerificationDesign{attempt, s}, {}};
  plan.points.push_back({nlohmann::json(s.coded).dump(), s.parameters.dump(),
                         replicate_seeds(spec.seed, seed_key(id), 0, spec.verify.replicates)});
  return plan;
}

Analysed<VerificationAnalysis> analyse_verification(const CampaignSpec& spec, const Runs& runs) {
  const auto points = summarize_points(runs);
  if (points.empty() || points.front().response.n < 2)
    return analysis_failed<VerificationAnalysis>("verification: fewer than 2 finished runs");
  VerificationAnalysis a;
  a.response = points.front().response;
  const SampleStats& s = a.response;
  const int n_target = std::max(2, spec.target.replicates);
  const doe::TTestResult t = doe::welch_t_test(s.mean, s.sd, s.n, spec.target.mean_deg, spec.target.sd_deg, n_target);
  // A t-test alone passes any mean when the replicates scatter widely; the mean must also lie
  // within the measured sd of the target (the paper's criterion: "not significantly different").
  a.target_mean = spec.target.mean_deg;
  a.target_sd = spec.target.sd_deg;
  a.relative_error_percent = 100.0 * (s.mean - spec.target.mean_deg) / spec.target.mean_deg;
  a.within_target_sd = std::abs(s.mean - spec.target.mean_deg) <= spec.target.sd_deg;
  a.t = t.t;
  a.df = t.df;
  a.p = t.p;
  a.passed = t.p >= spec.verify.alpha && a.within_target_sd;
  const std::string message = std::string(a.passed ? "verification passed: " : "verification failed: ") +
                              std::to_string(s.mean) + " +- " + std::to_string(s.sd) + " against " +
                              std::to_string(spec.target.mean_deg) + " (Welch p = " + std::to_string(t.p) + ")";
  return {std::move(a), false, message};
}

}  // namespace soilcal::service
