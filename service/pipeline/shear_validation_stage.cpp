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

// Every normal stress on `shear_n` seeds, and the AoR on `aor_n` when the design has none.
StagePlan ds_plan(const CampaignSpec& spec, int attempt, const ShearValidationDesign& d, int shear_n, int aor_n) {
  StagePlan plan{StageId{StageKind::shear_validation, attempt}, d, {}};
  for (std::size_t j = 0; j < d.levels_kPa.size(); ++j)
    plan.points.push_back(
        point({{"role", stage_name(StageKind::shear_validation)}, {"level", j}, {"normal_stress_kPa", d.levels_kPa[j]}},
              d.parameters, shear_seeds(spec, j, shear_n), shear_test(spec, d.levels_kPa[j])));
  if (!d.aor_base)
    plan.points.push_back(
        point({{"role", "aor"}, {"level", -1}}, d.parameters, aor_seeds(spec, aor_n), aor_test(spec)));
  return plan;
}

}  // namespace

bool can_validate(const CampaignSpec& spec, const Measurements& measured) {
  return spec.validate.enabled && measured.direct_shear.size() >= 2;
}

StagePlan plan_shear_validation(const CampaignSpec& spec, const ValidationStart& start) {
  return ds_plan(spec, 1, validation_design(spec, start), spec.validate.replicates,
                 base_aor_seeds(spec, start.measured.aor_deg.size()));
}

// The same points, the failing tests' on twice the seeds (their first seeds are the first
// round's, which the cache serves), within the validation's caps (kMaxAorSeeds, kMaxShearSeeds).
std::optional<StagePlan> plan_residual_recheck(const CampaignSpec& spec, const ShearValidation& ds, int attempt) {
  if (attempt != 2 || !ds.significant) return std::nullopt;
  const double margin = doe::significance_margin(ds.residual);
  if (margin < doe::kRecheckMargin) return std::nullopt;
  const auto& failed = ds.residual.failed_tests;
  auto rechecks = [&](std::string_view test) { return std::find(failed.begin(), failed.end(), test) != failed.end(); };
  ShearValidationDesign d = ds.design;
  d.recheck = ResidualRecheck{failed, margin, ds.residual};
  const int shear_n = rechecks(kShearTest)
                          ? std::max(spec.validate.replicates, std::min(2 * spec.validate.replicates, kMaxShearSeeds))
                          : spec.validate.replicates;
  const int aor_n = std::max(ds.aor_base().n, std::min(2 * ds.aor_base().n, kMaxAorSeeds));
  if (rechecks(kAorTest)) d.aor_base.reset();  // run here, on the validation's own AoR seeds
  return ds_plan(spec, attempt, d, shear_n, aor_n);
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
  const std::string recheck =
      design.recheck ? "re-checked on more seeds (first round: " + residual_summary(design.recheck->first) + "); " : "";
  const std::string message = line + recheck + residual_summary(v.residual) +
                              (v.significant ? ": significant residual" : ": no significant residual on any test") +
                              "; agreement: " + agreement_summary(v.agreement);
  return {std::move(v), false, message};
}

}  // namespace soilcal::service
