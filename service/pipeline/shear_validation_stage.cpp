// Stage 5 (ds): the calibrated set on the direct shear test at every measured normal stress,
// compared with the measured envelope (Liu et al. 2023, Sec. 3.4, Fig. 16).
#include <algorithm>
#include <cstdio>

#include "service/pipeline/validation_common.hpp"

namespace soilcal::service {
using nlohmann::json;
using namespace validation;

namespace {

ShearValidationDesign validation_design(const CampaignSpec& spec, const ValidationStart& start) {
  std::vector<ShearLevel> levels = start.measured.direct_shear;
  std::sort(levels.begin(), levels.end(),
            [](const auto& a, const auto& b) { return a.normal_stress_kPa < b.normal_stress_kPa; });
  ShearValidationDesign d;
  d.parameters = start.parameters;
  for (const auto& l : levels) {
    d.levels_kPa.push_back(l.normal_stress_kPa);
    for (double t : l.shear_strength_kPa) d.measured_points.push_back({l.normal_stress_kPa, t});
  }
  d.aor_target = start.measured.aor_deg.size() >= 2
                     ? sample_stats(start.measured.aor_deg)
                     : SampleStats{spec.target.mean_deg, spec.target.sd_deg, spec.target.replicates, {}};
  // The verification's AoR seeds serve when there are enough of them for the residual check.
  if (start.aor && start.aor->n >= base_aor_seeds(spec, start.measured.aor_deg.size())) d.aor_base = start.aor;
  return d;
}

// Which stresses failed and why; overlapping spheres mean the set is too soft for them.
std::string failed_levels_message(const Runs& runs) {
  std::string failed_levels, why;
  for (const auto& run : runs) {
    if (run.status != store::to_string(store::RunState::failed)) continue;
    const json coded = json::parse(run.coded_json);
    const std::string level = coded.contains("normal_stress_kPa")
                                  ? std::to_string(static_cast<int>(coded["normal_stress_kPa"].get<double>()))
                                  : "AoR";
    if (failed_levels.find(level) == std::string::npos) failed_levels += (failed_levels.empty() ? "" : ", ") + level;
    if (run.error && run.error->find("overlap") != std::string::npos)
      why =
          "; the spheres overlap beyond the engine's limit: the calibrated shear modulus is too soft for these "
          "stresses (Liu et al. 2023 raised it to 3e7 Pa for their DS test: give it in calibrated_parameters or "
          "fixed)";
  }
  return "direct shear validation: fewer than 2 normal stresses simulated (failed at " +
         (failed_levels.empty() ? std::string("none") : failed_levels) + " kPa" + why + ")";
}

}  // namespace

bool can_validate(const CampaignSpec& spec, const Measurements& measured) {
  return spec.validate.enabled && measured.direct_shear.size() >= 2;
}

StagePlan plan_shear_validation(const CampaignSpec& spec, const ValidationStart& start) {
  const ShearValidationDesign d = validation_design(spec, start);
  StagePlan plan{StageId{StageKind::shear_validation}, d, {}};
  for (std::size_t j = 0; j < d.levels_kPa.size(); ++j)
    plan.points.push_back(
        point({{"role", stage_name(StageKind::shear_validation)}, {"level", j}, {"normal_stress_kPa", d.levels_kPa[j]}},
              d.parameters, shear_seeds(spec, j, spec.validate.replicates), shear_test(spec, d.levels_kPa[j])));
  if (!d.aor_base)
    plan.points.push_back(point({{"role", "aor"}, {"level", -1}}, d.parameters,
                                aor_seeds(spec, base_aor_seeds(spec, start.measured.aor_deg.size())), aor_test(spec)));
  return plan;
}

Analysed<ShearValidation> analyse_shear_validation(const CampaignSpec& spec, const Runs& runs,
                                                   const ShearValidationDesign& design) {
  const Responses r = all_responses(runs);
  if (r.shear.size() < 2) return analysis_failed<ShearValidation>(failed_levels_message(runs));
  ShearValidation v;
  v.design = design;
  if (!v.design.aor_base) {
    if (r.aor.empty())
      return analysis_failed<ShearValidation>("direct shear validation: no AoR run of the calibrated set finished");
    v.design.aor_base = sample_stats(r.aor);
  }
  try {
    ShearComparison c = compare(spec, design, r);
    v.before = c.comparison;
    v.simulated_points = std::move(c.simulated);
    // Every measured test, not only the shear envelope: a wrong AoR is a residual too (issue 16).
    const ObservableSet set = observables(v.design, r.shear, v.aor_base());
    if (set.observables.empty())
      return analysis_failed<ShearValidation>("direct shear validation: no measured test can be checked (" +
                                              set.left_out.front() + ")");
    v.residual = doe::check_residual(set.observables, spec.validate.alpha);
    v.agreement = agreement(spec, set, v.residual);
    v.unchecked = set.left_out;
  } catch (const std::exception& e) {
    return analysis_failed<ShearValidation>(std::string("direct shear validation: ") + e.what());
  }
  v.significant = v.residual.significant;
  char line[160];
  std::snprintf(line, sizeof line, "direct shear validation: RMSE %.2f kPa, cohesion offset %.2f kPa; ",
                v.before.rmse_kPa, v.before.cohesion_offset_kPa);
  const std::string message = line + residual_summary(v.residual) +
                              (v.significant ? ": significant residual" : ": no significant residual on any test") +
                              "; agreement: " + agreement_summary(v.agreement);
  return {std::move(v), false, message};
}

}  // namespace soilcal::service
