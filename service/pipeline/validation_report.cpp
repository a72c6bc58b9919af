// The validation report: what the ds, effects, recal and confirm stages found, for people.
#include <cmath>

#include "service/json/analysis_json.hpp"
#include "service/pipeline/effect_catalogue.hpp"
#include "service/pipeline/stages.hpp"
#include "service/pipeline/validation_common.hpp"

namespace soilcal::service {
using nlohmann::json;

namespace {

json test_errors(const doe::EnvelopeComparison& cmp) {
  return {{"rmse_kPa", cmp.rmse_kPa},
          {"rmse_floor_kPa", cmp.rmse_floor_kPa},
          {"max_relative_error", cmp.max_relative_error},
          {"cohesion_kPa", cmp.simulated.cohesion_kPa},
          {"friction_angle_deg", cmp.simulated.friction_angle_deg},
          {"measured_cohesion_kPa", cmp.measured.cohesion_kPa},
          {"measured_friction_angle_deg", cmp.measured.friction_angle_deg},
          {"significant", cmp.significant},
          {"joint_p", cmp.joint_p},
          {"levels", cmp.levels}};
}

json aor_errors(const SampleStats& aor, const SampleStats& target) {
  const double m = aor.mean, t = target.mean;
  return {{"mean_deg", m},
          {"sd_deg", aor.sd},
          {"n", aor.n},
          {"error_deg", m - t},
          {"relative_error", (m - t) / t},
          {"within_measured_sd", std::abs(m - t) <= target.sd}};
}

json added_effect(const ShearValidation& ds, const Recalibration& recal) {
  const EffectCandidate& c = effect_candidate(recal.candidate);
  json changed = json::object();
  for (const auto& [k, v] : recal.parameters.items())
    if (ds.design.parameters.value(k, json()) != v) changed[k] = v;
  return {
      {"name", c.name},
      {"description", c.description},
      {"parameter", c.parameter},
      {"value", recal.value},
      {"value_interval", recal.value_interval},
      // the two tests' joint misfit at the value: a small p says they pull apart
      {"misfit", {{"chi2", recal.misfit}, {"df", recal.misfit_df}, {"p", recal.misfit_p}}},
      {"curve_noise", {{"shear_point_kPa", recal.shear_point_variance}, {"aor_point_deg", recal.aor_point_variance}}},
      {"changed_parameters", changed},
      {"predicted_shear_kPa", recal.predicted_shear_kPa},
      {"predicted_aor_deg", recal.predicted_aor_deg},
      {"at_design_edge", recal.at_bound}};
}

// What the loop concluded. Validated only when the set it ends with agrees with every measured
// test within plan.validate's tolerances (doe/agreement): a residual that is merely not
// significant leaves the agreement undetermined, and `agreement_summary` says which test's
// interval is too wide and what standard error would decide it.
json conclusion(const ShearValidation& ds, const std::optional<EffectsAnalysis>& effects,
                const std::optional<Confirmation>& confirm) {
  const doe::AgreementCheck& last = confirm ? confirm->agreement : ds.agreement;
  json c{{"validated", last.verdict == doe::Agreement::agrees},
         {"outcome", ds.significant ? json(nullptr) : json("nothing_to_add")},
         {"failed_tests", ds.significant ? json(ds.residual.failed_tests) : json::array()},
         {"agreement", last},
         {"agreement_summary", validation::agreement_summary(last)}};
  if (!ds.significant) return c;
  if (effects) c["outcome"] = doe::to_string(effects->outcome);
  if (confirm) c["failed_tests_after"] = confirm->residual.failed_tests;
  else c["validated"] = false;  // the set it ends with is the one that failed
  return c;
}

// The evidence (doe/effect_evidence) and, for the page's bars, the candidates as it reads them.
json attribution(const EffectsAnalysis& e) {
  return {{"outcome", doe::to_string(e.outcome)},
          {"candidates", e.evidence.value("candidates", json::array())},
          {"chosen", e.chosen ? json(*e.chosen) : json(nullptr)},
          {"contenders", e.contenders},
          {"reason", e.reason},
          {"seeds", e.seeds},  // per signature value, and why (effects_2, ...: more when too noisy)
          {"skipped", e.skipped}};
}

}  // namespace

json validation_report(const std::optional<ShearValidation>& ds, const std::optional<EffectsAnalysis>& effects,
                       const std::optional<Recalibration>& recal, const std::optional<Confirmation>& confirm) {
  if (!ds) return nullptr;
  const SampleStats& target = ds->design.aor_target;
  json report{{"measured",
               {{"direct_shear_points", ds->design.measured_points},
                {"levels_kPa", ds->design.levels_kPa},
                {"angle_of_repose", target}}},
              {"before",
               {{"parameters", ds->design.parameters},
                {"direct_shear", test_errors(ds->before)},
                {"angle_of_repose", aor_errors(ds->aor_base(), target)},
                {"simulated_points", ds->simulated_points},
                {"envelope_comparison", ds->before},
                {"residual", ds->residual},
                {"unchecked", ds->unchecked}}},
              {"residual_significant", ds->significant},
              // ds_2: the first round's residual, significant near its threshold, re-checked on more seeds
              {"residual_recheck", ds->design.recheck ? json(*ds->design.recheck) : json(nullptr)},
              {"added_effect", nullptr}};
  report.update(conclusion(*ds, effects, confirm));
  if (effects) {
    report["attribution"] = attribution(*effects);
    report["evidence"] = effects->evidence;
  }
  if (recal) report["added_effect"] = added_effect(*ds, *recal);
  if (confirm) {
    report["after"] = {{"parameters", confirm->parameters},
                       {"direct_shear", test_errors(confirm->after)},
                       {"angle_of_repose", aor_errors(confirm->aor, target)},
                       {"simulated_points", confirm->simulated_points},
                       {"envelope_comparison", confirm->after},
                       {"residual", confirm->residual}};
    const double before = ds->before.rmse_kPa, after = confirm->after.rmse_kPa;
    const double floor = confirm->after.rmse_floor_kPa;
    report["direct_shear_rmse_ratio"] = after > 0 ? before / after : 0.0;
    // what the replicates allow: a right model's RMSE is the noise floor on average
    report["direct_shear_rmse_ratio_at_floor"] = floor > 0 ? before / floor : 0.0;
  }
  return report;
}

// The last effects stage's evidence (effects_2, ... weigh again on more seeds) is the one that counts.
json validation_report(const CampaignHistory& history) {
  return validation_report(history.analysis_if<ShearValidation>(StageKind::shear_validation),
                           history.analysis_if<EffectsAnalysis>(StageKind::effects),
                           history.analysis_if<Recalibration>(StageKind::recalibration),
                           history.analysis_if<Confirmation>(StageKind::confirmation));
}

}  // namespace soilcal::service
