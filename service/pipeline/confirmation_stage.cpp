// Stage 8 (confirm): the recalibrated set on both tests with seeds of its own, and the errors
// after (Liu et al. 2023, Sec. 3.5: the error before and after the bonds). The recalibration was
// fitted on the ds stage's seeds (the evidence's); confirmed on those, a set would be judged on
// its own fit.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "service/pipeline/validation_common.hpp"

namespace soilcal::service {
using nlohmann::json;
using namespace validation;

namespace {

// Seeds for an observable after: enough that the simulated mean carries at most half the
// variance of the measured one (sd_s^2 / n_s <= sd_m^2 / (2 n_m)), so the errors after are the
// measurement's, not the seeds'. The simulated sd counts as at least the measured one: the ds
// stage's 2-3 seeds estimate it poorly (on one engine build three AoR seeds showed a third of the
// scatter that fresh seeds then had).
int seeds_after(const doe::Observable& o, int at_least, int at_most) {
  const double ratio = std::max(1.0, o.simulated.sd / o.measured.sd);
  const double wanted = std::ceil(2.0 * o.measured.n * ratio * ratio);
  return std::clamp(static_cast<int>(std::min(wanted, static_cast<double>(at_most))), at_least, at_most);
}

// Per level (-1: the AoR), the seeds of the confirmation: plan.validate.confirm_replicates (shear)
// and aor_replicates at least, kMaxShearSeeds and kMaxAorSeeds at most.
std::map<int, int> confirmation_seeds(const CampaignSpec& spec, const ShearValidation& ds) {
  const ObservableSet set = observables(ds);
  std::map<int, int> seeds;
  for (std::size_t i = 0; i < set.observables.size(); ++i) {
    const bool aor = set.level[i] < 0;
    seeds[set.level[i]] = aor ? seeds_after(set.observables[i], spec.validate.aor_replicates, kMaxAorSeeds)
                              : seeds_after(set.observables[i], spec.validate.confirm_replicates, kMaxShearSeeds);
  }
  return seeds;
}

}  // namespace

StagePlan plan_confirmation(const CampaignSpec& spec, const ShearValidation& ds, const Recalibration& recal) {
  const ConfirmationDesign design{recal.parameters};
  const auto& levels = ds.design.levels_kPa;
  StagePlan plan{StageId{StageKind::confirmation}, design, {}};
  const std::map<int, int> seeds = confirmation_seeds(spec, ds);
  auto seeds_at = [&](int level, int fallback) {
    const auto it = seeds.find(level);
    return it == seeds.end() ? fallback : it->second;
  };
  for (std::size_t j = 0; j < levels.size(); ++j) {
    const int n = seeds_at(static_cast<int>(j), spec.validate.confirm_replicates);
    plan.points.push_back(point({{"level", j}}, design.parameters,
                                fresh_seeds(spec, StageKind::confirmation, static_cast<int>(j), n),
                                shear_test(spec, levels[j])));
  }
  const int n_aor = seeds_at(-1, spec.validate.aor_replicates);
  plan.points.push_back(point({{"level", -1}}, design.parameters,
                              fresh_seeds(spec, StageKind::confirmation, static_cast<int>(levels.size()), n_aor),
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
