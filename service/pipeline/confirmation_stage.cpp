// Stage 8 (confirm): the recalibrated set on both tests with seeds of its own, and the errors
// after (Liu et al. 2023, Sec. 3.5: the error before and after the bonds). The recalibration was
// fitted on the ds stage's first seeds; a set confirmed on those would be judged on its own fit.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "service/pipeline/validation_common.hpp"

namespace soilcal::service {
using nlohmann::json;
using namespace validation;

namespace {

// The AoR after is read against the measured band (within its sd, and agreement within the
// tolerance): enough seeds that the simulated mean's standard error is a third of the measured
// sd, from the calibrated set's seed sd (e.g. 20 for the quick preset's ~7 deg against a measured
// 4-7 deg), at least plan.validate.aor_replicates and at most 20 (a quick AoR run is ~3 s).
int aor_seeds_after(const CampaignSpec& spec, const ShearValidation& ds) {
  constexpr int kMaxSeeds = 20;
  const double ratio = ds.aor_base().sd / aor_sd_floor(ds.design.aor_target);
  const double wanted = std::ceil(9.0 * ratio * ratio);
  return std::max(spec.validate.aor_replicates, static_cast<int>(std::min(wanted, double{kMaxSeeds})));
}

}  // namespace

StagePlan plan_confirmation(const CampaignSpec& spec, const ShearValidation& ds, const Recalibration& recal) {
  const ConfirmationDesign design{recal.parameters};
  const auto& levels = ds.design.levels_kPa;
  StagePlan plan{StageId{StageKind::confirmation}, design, {}};
  for (std::size_t j = 0; j < levels.size(); ++j)
    plan.points.push_back(
        point({{"level", j}}, design.parameters,
              fresh_seeds(spec, StageKind::confirmation, static_cast<int>(j), spec.validate.confirm_replicates),
              shear_test(spec, levels[j])));
  plan.points.push_back(
      point({{"level", -1}}, design.parameters,
            fresh_seeds(spec, StageKind::confirmation, static_cast<int>(levels.size()), aor_seeds_after(spec, ds)),
            aor_test(spec)));
  return plan;
}

Analysed<Confirmation> analyse_confirmation(const CampaignSpec& spec, const Runs& runs,
                                            const ConfirmationDesign& design, const ShearValidation& ds) {
  const Responses r = all_responses(runs);
  if (r.shear.size() < 2 || r.aor.empty()) return analysis_failed<Confirmation>("confirmation: too few runs finished");
  Confirmation c;
  c.aor = sample_stats(r.aor);
  try {
    ShearComparison cmp = compare(spec, ds.design, r);
    c.after = cmp.comparison;
    c.simulated_points = std::move(cmp.simulated);
    const ObservableSet set = observables(ds.design, r.shear, c.aor);
    if (!set.observables.empty()) {
      c.residual = doe::check_residual(set.observables, spec.validate.alpha);
      c.agreement = agreement(spec, set, c.residual);
    }
  } catch (const std::exception& e) {
    return analysis_failed<Confirmation>(std::string("confirmation: ") + e.what());
  }
  c.parameters = design.parameters;
  const SampleStats& target = ds.design.aor_target;
  c.aor_within_sd = std::abs(c.aor.mean - target.mean) <= target.sd;
  char line[200];
  std::snprintf(line, sizeof line,
                "confirmation (fresh seeds): direct shear RMSE %.2f -> %.2f kPa, AoR %.2f deg (target %.2f +- %.2f); ",
                ds.before.rmse_kPa, c.after.rmse_kPa, c.aor.mean, target.mean, target.sd);
  const std::string message = line + residual_summary(c.residual) + "; agreement: " + agreement_summary(c.agreement);
  return {std::move(c), false, message};
}

}  // namespace soilcal::service
