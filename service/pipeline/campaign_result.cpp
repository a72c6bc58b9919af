// The result document of a finished campaign (what GET /api/campaigns/{id}/parameters serves).
#include "service/pipeline/stage_plan.hpp"
#include "service/pipeline/validation_stage.hpp"

namespace soilcal::service {
using nlohmann::json;

json analysis_named(const std::vector<store::StageRecord>& stages, const std::string& name) {
  for (const auto& s : stages)
    if (s.name == name && s.state == "done" && !s.analysis_json.empty()) return json::parse(s.analysis_json);
  return nullptr;
}

json campaign_result(const store::CampaignRecord& c, const CampaignSpec& spec, const std::vector<store::StageRecord>& stages) {
  json result;
  json provenance{{"campaign_id", c.id}, {"campaign", spec.name}, {"rig", spec.rig}, {"preset", spec.preset}, {"seed", spec.seed},
                  {"target_aor_deg", spec.target.mean_deg}};
  // The last verification stage tried (verify, verify_2, ...).
  const store::StageRecord* verify = nullptr;
  for (const auto& s : stages)
    if (s.name.rfind("verify", 0) == 0 && s.state == "done") verify = &s;
  std::string method;
  if (verify) {
    const json design = json::parse(verify->design_json), analysis = json::parse(verify->analysis_json);
    const json& solution = design.at("solution");
    const bool passed = analysis.at("passed").get<bool>();
    result = {{"parameters", solution.at("parameters")},
              {"calibrated", solution.at("values")},
              {"verified", passed},
              {"verification", analysis},
              {"solution_rank", design.at("solution_rank")},
              {"predicted", solution.at("predicted")},
              {"prediction_interval", {solution.at("pi_low"), solution.at("pi_high")}}};
    if (!passed) {
      result["note"] = "no solution passed verification; this is the last one tried";
      result["diagnosis"] = verification_diagnosis(spec, stages);
    }
    provenance["screened_factors"] = analysis_named(stages, "pb").at("selected");
    provenance["surface_r2"] = analysis_named(stages, "bb").at("r2");
    method = "Plackett-Burman -> steepest path -> Box-Behnken -> NLopt solve -> verification";
  } else {
    result = {{"parameters", parameter_set(spec, spec.calibrated)}, {"calibrated", spec.calibrated}, {"verified", nullptr}};
    method = "given parameter set";
  }
  const json report = validation_report(analysis_named(stages, "ds"), analysis_named(stages, "effects"),
                                        analysis_named(stages, "recal"), analysis_named(stages, "confirm"));
  if (!report.is_null()) {
    result["validation"] = report;
    method += " -> direct shear validation";
    if (!report.at("added_effect").is_null()) {
      result["parameters_before_validation"] = result["parameters"];
      result["parameters"] = report.at("after").at("parameters");
      result["added_effect"] = report.at("added_effect");
      method += " -> residual attribution -> recalibration of " + report.at("added_effect").at("name").get<std::string>() +
                " -> confirmation";
    }
  }
  provenance["method"] = method;
  result["provenance"] = provenance;
  return result;
}

}  // namespace soilcal::service
