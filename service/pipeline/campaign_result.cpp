// The result document of a finished campaign (what GET /api/campaigns/{id}/parameters serves).
#include "core/rigs/presets.hpp"
#include "service/pipeline/stages.hpp"

namespace soilcal::service {
using nlohmann::json;

namespace {

// The last verification tried (verify, verify_2, ...): its solution and outcome.
json verified_result(const CampaignSpec& spec, const CampaignHistory& history, const store::StageRecord& verify) {
  const auto design = json::parse(verify.design_json).get<VerificationDesign>();
  const auto analysis = json::parse(verify.analysis_json).get<VerificationAnalysis>();
  const TargetSolution& s = design.solution;
  json result = {{"parameters", s.parameters},
                 {"calibrated", s.values},
                 {"verified", analysis.passed},
                 {"verification", analysis},
                 {"solution_rank", design.solution_rank},
                 {"predicted", s.predicted},
                 {"prediction_interval", {s.pi_low, s.pi_high}}};
  if (!analysis.passed) {
    result["note"] = "no solution passed verification; this is the last one tried";
    result["diagnosis"] = verification_diagnosis(spec, history);
  }
  return result;
}

json optional_deg(const std::optional<double>& v) { return v ? json(*v) : json(); }

// The latest tillage request on this campaign's parameters: its conditions and their draft.
json tillage_result(const store::StageRecord& stage) {
  json design = json::parse(stage.design_json);
  design.erase("parameters");  // the result's own
  return {{"stage", stage.name}, {"design", design}, {"analysis", json::parse(stage.analysis_json)}};
}

}  // namespace

// What the preset's coarse particles read against the paper's 1.5 mm ones (presets.hpp,
// docs/RESOLUTION.md): the calibrated parameters carry this bias of the virtual test.
json preset_bias(const CampaignSpec& spec) {
  core::Preset preset = core::Preset::standard;
  try {
    preset = core::preset_from_name(spec.preset);
  } catch (const std::invalid_argument&) {
    return nullptr;
  }
  const core::ResolutionBias b = core::aor_resolution_bias(preset);
  const std::string estimator(core::heap_estimator_name(core::aor_coarse_graining(preset).response));
  json j{{"against", "1.5 mm particles (the paper preset)"},
         {"estimator", estimator},
         {"rolling", "epsd"},
         {"table6_deg", optional_deg(b.table6_deg)},
         {"gamma_low_deg", optional_deg(b.gamma_low_deg)},
         {"gamma_high_deg", optional_deg(b.gamma_high_deg)},
         {"seeds", b.seeds},
         {"reference_seeds", b.reference_seeds},
         {"over_pb_design", nullptr},
         {"source", "docs/RESOLUTION.md (bench/aor_resolution.sh)"}};
  if (const auto& d = b.pb_design)
    j["over_pb_design"] = {{"points", d->points},
                           {"mean_deg", d->mean_deg},
                           {"rms_deg", d->rms_deg},
                           {"max_abs_deg", d->max_abs_deg},
                           {"columns_standing", d->columns},
                           {"runs", d->runs},
                           {"seeds", d->seeds},
                           {"reference_seeds", d->reference_seeds}};
  if (spec.rolling != "epsd" || spec.target.aor_estimator != estimator)
    j["note"] = "measured with EPSD rolling and the " + estimator + " estimator; this campaign uses " + spec.rolling +
                " and " + spec.target.aor_estimator + ", for which no bias was measured";
  return j;
}

json campaign_result(const store::CampaignRecord& c, const CampaignSpec& spec, const CampaignHistory& history) {
  json result;
  json provenance{{"campaign_id", c.id},   {"campaign", spec.name}, {"rig", spec.rig},
                  {"preset", spec.preset}, {"seed", spec.seed},     {"target_aor_deg", spec.target.mean_deg}};
  std::string method;
  if (const auto* verify = history.last_done(StageKind::verification)) {
    result = verified_result(spec, history, *verify);
    provenance["screened_factors"] = history.analysis<ScreeningAnalysis>(StageKind::screening).selected;
    provenance["surface_r2"] = history.analysis<SurfaceAnalysis>(StageKind::surface).r2;
    method = "Plackett-Burman -> steepest path -> Box-Behnken -> NLopt solve -> verification";
  } else {
    result = {
        {"parameters", parameter_set(spec, spec.calibrated)}, {"calibrated", spec.calibrated}, {"verified", nullptr}};
    method = "given parameter set";
  }
  const json report = validation_report(history);
  if (!report.is_null()) {
    result["validation"] = report;
    method += " -> direct shear validation";
    if (!report.at("added_effect").is_null()) {
      result["added_effect"] = report.at("added_effect");
      method += " -> residual attribution -> recalibration of " +
                report.at("added_effect").at("name").get<std::string>() + " -> confirmation";
      // the recalibrated set replaces the verified one only when no test failed its confirmation
      // (validated needs agreement within the tolerances too, which a noisy preset rarely gives);
      // otherwise both are given and the choice is left to the user, with the reason
      const json* after = report.contains("after") ? &report.at("after") : nullptr;
      if (after && !after->at("residual").at("significant").get<bool>()) {
        result["parameters_before_validation"] = result["parameters"];
        result["parameters"] = after->at("parameters");
      } else {
        if (after) result["recalibrated_parameters"] = after->at("parameters");
        result["parameters_choice"] =
            after ? "undetermined: the recalibrated set did not pass its confirmation (failed tests in "
                    "validation.failed_tests_after); the verified set is kept as parameters"
                  : "undetermined: the recalibrated set was not confirmed; the verified set is kept as parameters";
      }
    }
  }
  if (const auto* tillage = history.last_done(StageKind::tillage)) result["tillage"] = tillage_result(*tillage);
  provenance["method"] = method;
  result["provenance"] = provenance;
  result["preset_bias"] = preset_bias(spec);
  return result;
}

}  // namespace soilcal::service
