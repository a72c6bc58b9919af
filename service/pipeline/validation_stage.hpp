#pragma once
/// Stages 5-8 of a campaign (issue 6, paper Sec. 3.4-3.5): validate the calibrated parameters on
/// the direct shear test, trace a significant residual to the effect the model lacks, recalibrate
/// that effect against both tests, and confirm.
///
///   ds       the calibrated set at every measured normal stress (replicate seeds), and its AoR
///            when no verification stage measured it; analysis: envelope comparison.
///   effects  every catalogue candidate at its signature values, with the ds stage's first seed
///            at each level (common random numbers); analysis: attribution of the residual.
///   recal    the chosen effect at three values around its attributed value; analysis: fitted
///            curves per normal stress and NLopt on the joint misfit of both tests.
///   confirm  the recalibrated set with the ds stage's seeds; analysis: the errors after.
/// Each analysis carries what the next stage needs, so stages read only their predecessors.

#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "service/campaign/measurements.hpp"
#include "service/pipeline/stage_plan.hpp"

namespace soilcal::service {

/// What the validation starts from.
struct ValidationStart {
  nlohmann::json parameters;  ///< the calibrated set (complete)
  Measurements measured;
  /// AoR of the calibrated set from a verification stage (mean, sd, n); nullopt: the ds stage runs it.
  std::optional<nlohmann::json> aor;
};

/// True when the measurements allow a validation (>= 2 direct shear levels).
bool can_validate(const CampaignSpec& spec, const Measurements& measured);

StagePlan plan_ds(const CampaignSpec& spec, const ValidationStart& start);
StageAnalysis analyze_ds(const CampaignSpec& spec, const std::vector<store::RunRecord>& runs, const nlohmann::json& design);
StagePlan plan_effects(const CampaignSpec& spec, const nlohmann::json& ds_analysis);
StageAnalysis analyze_effects(const CampaignSpec& spec, const std::vector<store::RunRecord>& runs,
                              const nlohmann::json& ds_analysis);
StagePlan plan_recal(const CampaignSpec& spec, const nlohmann::json& ds_analysis, const nlohmann::json& effects_analysis);
StageAnalysis analyze_recal(const CampaignSpec& spec, const std::vector<store::RunRecord>& runs, const nlohmann::json& design,
                            const nlohmann::json& ds_analysis, const nlohmann::json& effects_analysis);
StagePlan plan_confirm(const CampaignSpec& spec, const nlohmann::json& ds_analysis, const nlohmann::json& recal_analysis);
StageAnalysis analyze_confirm(const CampaignSpec& spec, const std::vector<store::RunRecord>& runs, const nlohmann::json& design,
                              const nlohmann::json& ds_analysis);

/// The validation report from the analyses of the stages that ran (null ones did not):
/// residual before (and after), the candidates' evidence, the added effect and its parameters.
nlohmann::json validation_report(const nlohmann::json& ds_analysis, const nlohmann::json& effects_analysis,
                                 const nlohmann::json& recal_analysis, const nlohmann::json& confirm_analysis);

}  // namespace soilcal::service
