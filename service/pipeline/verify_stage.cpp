// Stage 4: verification of a solution by replicate simulations against the measured response
// (paper Sec. 3.3: 44.034 +- 0.911 simulated against 44.32 +- 2.001 measured).
#include <cmath>

#include "doe/hypothesis_tests.hpp"
#include "service/pipeline/stage_plan.hpp"

namespace soilcal::service {
using nlohmann::json;

StagePlan plan_verify(const CampaignSpec& spec, const json& surface_analysis, int attempt) {
  const auto& solutions = surface_analysis.at("solutions");
  const std::string name = attempt == 1 ? "verify" : "verify_" + std::to_string(attempt);
  const json& s = solutions.at(static_cast<std::size_t>(attempt - 1));
  StagePlan plan{name, {{"solution_rank", attempt}, {"solution", s}}, {}};
  store::NewPoint p{s["coded"].dump(), s["parameters"].dump(), {}};
  for (int r = 0; r < spec.verify.replicates; ++r)
    p.replicate_seeds.push_back(static_cast<std::int64_t>(run_seed(spec.seed, name, 0, r)));
  plan.points.push_back(std::move(p));
  return plan;
}

StageAnalysis analyze_verify(const CampaignSpec& spec, const std::vector<store::RunRecord>& runs) {
  StageAnalysis out;
  const auto points = summarize_points(runs);
  if (points.empty() || points.front().n < 2) {
    out.failed = true;
    out.message = "verification: fewer than 2 finished runs";
    out.analysis = {{"error", out.message}};
    return out;
  }
  const PointSummary& s = points.front();
  json values = json::array();
  for (const auto& r : runs)
    if (r.status == "done" && r.response) values.push_back(*r.response);
  const int n_target = std::max(2, spec.target.replicates);
  const doe::TTestResult t = doe::welch_t_test(s.mean, s.sd, s.n, spec.target.mean_deg, spec.target.sd_deg, n_target);
  // A t-test alone passes any mean when the replicates scatter widely; the mean must also lie
  // within the measured sd of the target (the paper's criterion: "not significantly different").
  const bool within_sd = std::abs(s.mean - spec.target.mean_deg) <= spec.target.sd_deg;
  const bool passed = t.p >= spec.verify.alpha && within_sd;
  out.analysis = {{"mean", s.mean}, {"sd", s.sd}, {"n", s.n}, {"values", values},
                  {"target_mean", spec.target.mean_deg}, {"target_sd", spec.target.sd_deg},
                  {"relative_error_percent", 100.0 * (s.mean - spec.target.mean_deg) / spec.target.mean_deg},
                  {"within_target_sd", within_sd},
                  {"t", t.t}, {"df", t.df}, {"p", t.p}, {"passed", passed}};
  out.message = std::string("verification ") + (passed ? "passed" : "failed") + ": " + std::to_string(s.mean) +
                " +- " + std::to_string(s.sd) + " against " + std::to_string(spec.target.mean_deg) +
                " (Welch p = " + std::to_string(t.p) + ")";
  return out;
}

}  // namespace soilcal::service
