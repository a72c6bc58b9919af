#pragma once
/// What every stage of a campaign produces and consumes.
///
/// A stage is planned (a design: points with their parameter sets and replicate seeds), its runs
/// are executed, then it is analysed. Plans and analyses are pure functions of the spec and of
/// the stored runs of earlier stages, so a restarted service recomputes nothing it has not got.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "doe/least_squares.hpp"
#include "doe/factor.hpp"
#include "service/campaign/campaign_spec.hpp"
#include "store/campaign_store.hpp"

namespace soilcal::service {

struct StagePlan {
  std::string name;  ///< pb, sa, bb, verify, verify_2, ...
  nlohmann::json design;
  std::vector<store::NewPoint> points;
};

/// The outcome of analysing a finished stage.
struct StageAnalysis {
  nlohmann::json analysis;        ///< shown by the API and the page
  bool failed = false;            ///< the campaign cannot go on (analysis says why)
  std::string message;            ///< one line for the event log
};

/// Seed of replicate `replicate` of point `point` of `stage`: splitmix64 of the master seed and
/// the three keys, so every run of a campaign has its own reproducible seed.
std::uint64_t run_seed(std::uint64_t master, const std::string& stage, int point, int replicate);
/// Seed of a retry after `attempt` failures.
std::uint64_t retry_seed(std::uint64_t seed, int attempt);

/// The coded factor values of a point (stored as JSON) read back.
std::map<std::string, double> coded_values(const store::RunRecord& run);

/// Replicates of each point: (mean, sd, n) of the responses of finished runs, by point index.
struct PointSummary {
  int index = 0;
  double mean = 0, sd = 0;
  int n = 0;
  nlohmann::json coded, params;
};
std::vector<PointSummary> summarize_points(const std::vector<store::RunRecord>& runs);

// ---- the stages (one file each) ----
StagePlan plan_screening(const CampaignSpec& spec);
StageAnalysis analyze_screening(const CampaignSpec& spec, const std::vector<store::RunRecord>& runs);
/// The screening runs as a dataset (factorial runs only; centre responses optionally returned).
doe::Dataset screening_dataset(const CampaignSpec& spec, const std::vector<store::RunRecord>& runs,
                               std::vector<double>* center_responses = nullptr);
/// The spec's factors as doe factors (symbol, PB low and high).
std::vector<doe::Factor> doe_factors(const CampaignSpec& spec);

StagePlan plan_path(const CampaignSpec& spec, const std::vector<store::RunRecord>& screening_runs,
                    const nlohmann::json& screening_analysis);
StageAnalysis analyze_path(const CampaignSpec& spec, const std::vector<store::RunRecord>& runs, const nlohmann::json& design);

StagePlan plan_surface(const CampaignSpec& spec, const nlohmann::json& path_design, const nlohmann::json& path_analysis,
                       const nlohmann::json& screening_analysis);
/// Fits the quadratic, runs the ANOVA and the diagnosis, and solves for the target; the ranked
/// solutions (complete parameter sets) are in analysis["solutions"].
StageAnalysis analyze_surface(const CampaignSpec& spec, const std::vector<store::RunRecord>& runs,
                              const nlohmann::json& design);

/// Verification of solution number `attempt` (1-based) of the surface analysis.
StagePlan plan_verify(const CampaignSpec& spec, const nlohmann::json& surface_analysis, int attempt);
StageAnalysis analyze_verify(const CampaignSpec& spec, const std::vector<store::RunRecord>& runs);

/// The analysis of the stage called `name` (null if it did not run).
nlohmann::json analysis_named(const std::vector<store::StageRecord>& stages, const std::string& name);

/// Why no solution passed verification and what to try (null if none was verified): the
/// verified means against the target band, the seed sd and screening noise seen, and changes to
/// the plan ({field, value, why}) sized from that noise.
nlohmann::json verification_diagnosis(const CampaignSpec& spec, const std::vector<store::StageRecord>& stages);

/// The campaign's result document: the parameter set to use (the recalibrated one if the
/// validation added an effect, else the verified or given one), the AoR verification, the
/// validation report, and the provenance.
nlohmann::json campaign_result(const store::CampaignRecord& campaign, const CampaignSpec& spec,
                               const std::vector<store::StageRecord>& stages);

}  // namespace soilcal::service
