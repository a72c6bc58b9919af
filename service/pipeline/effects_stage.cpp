// Stage 6 (effects): every candidate effect of the catalogue at its signature values, and the
// attribution of the ds residual to them (Liu et al. 2023, Sec. 3.5: the missing bonds).
#include "doe/effect_attribution.hpp"
#include "service/pipeline/effect_catalogue.hpp"
#include "service/pipeline/validation_common.hpp"

namespace soilcal::service {
using nlohmann::json;
using namespace validation;

namespace {

constexpr const char* kBase = "base";  // the coded name of the calibrated set's own runs

// One candidate's signature from the runs; nullopt when a value's runs did not all finish.
std::optional<doe::EffectSignature> signature_of(const EffectCandidate& c, const ShearValidation& ds, const Runs& runs,
                                                 const Responses& base_r) {
  const std::size_t levels = ds.design.levels_kPa.size();
  doe::EffectSignature s{c.name, c.parameter, c.log_scale, {}, 0, {}, {}};
  const double b = c.value_in(ds.design.parameters);
  for (double v : c.signature_values(ds.design.parameters)) {
    const Responses r = v == b ? base_r : responses(runs, [&](const json& k) {
      return k.at("candidate") == c.name && same_value(k.at("value").get<double>(), v);
    });
    const std::vector<double> row = r.first_shear(levels);
    if (r.shear.size() != levels || row.empty() || r.aor.empty()) return std::nullopt;
    if (v == b) s.base_index = s.values.size();
    s.values.push_back(v);
    s.shear_kPa.push_back(row);
    s.aor_deg.push_back(r.aor.front());
  }
  return s;
}

doe::ResidualTarget residual_target(const ShearValidation& ds) {
  doe::ResidualTarget t;
  t.normal_stress_kPa = ds.design.levels_kPa;
  for (const auto& l : ds.before.levels) t.residual_kPa.push_back(l.residual_kPa);
  t.standard_error_kPa = level_errors(ds.before);
  t.aor_base_deg = ds.aor_base().mean;
  t.aor_target_deg = ds.design.aor_target.mean;
  t.aor_sd_deg = aor_sd_floor(ds.design.aor_target);
  return t;
}

}  // namespace

StagePlan plan_effects(const CampaignSpec& spec, const ShearValidation& ds) {
  const ParameterSet& base = ds.design.parameters;
  const auto& levels = ds.design.levels_kPa;
  EffectsDesign design{spec.validate.candidates, {}};
  StagePlan plan{StageId{StageKind::effects}, json(), {}};
  auto add_set = [&](const std::string& candidate, double value, const ParameterSet& params) {
    for (std::size_t j = 0; j < levels.size(); ++j)
      plan.points.push_back(point({{"candidate", candidate}, {"value", value}, {"level", j}}, params,
                                  {shear_seed(spec, j, 0)}, shear_test(spec, levels[j])));
    plan.points.push_back(point({{"candidate", candidate}, {"value", value}, {"level", -1}}, params,
                                {aor_seed(spec, 0)}, aor_test(spec)));
  };
  add_set(kBase, 0.0, base);  // the ds runs with the first seeds: reused from the cache
  for (const auto& name : spec.validate.candidates) {
    const EffectCandidate& c = effect_candidate(name);
    const double b = c.value_in(base);
    for (double v : c.signature_values(base)) {
      design.values[name].push_back(v);
      if (v != b) add_set(name, v, c.apply(base, v));
    }
  }
  plan.design = design;
  return plan;
}

Analysed<EffectsAnalysis> analyse_effects(const CampaignSpec& spec, const Runs& runs, const ShearValidation& ds) {
  const Responses base_r = responses(runs, [](const json& c) { return c.at("candidate") == kBase; });
  if (base_r.shear.size() != ds.design.levels_kPa.size() || base_r.aor.empty())
    return analysis_failed<EffectsAnalysis>("effects: the base runs did not all finish");
  EffectsAnalysis a;
  std::vector<doe::EffectSignature> signatures;
  for (const auto& name : spec.validate.candidates) {
    const auto s = signature_of(effect_candidate(name), ds, runs, base_r);
    if (!s) {
      a.skipped.push_back(name);
      continue;
    }
    a.signatures.emplace(name, *s);
    signatures.push_back(*s);
  }
  if (signatures.empty()) return analysis_failed<EffectsAnalysis>("effects: no candidate's signature finished");
  const doe::Attribution attribution =
      doe::attribute_residual(residual_target(ds), signatures, spec.validate.min_explained_fraction);
  a.candidates = attribution.candidates;
  a.reason = attribution.reason;
  a.base_aor_seed0_deg = base_r.aor.front();
  if (attribution.chosen >= 0) {
    const auto& chosen = attribution.candidates[static_cast<std::size_t>(attribution.chosen)];
    a.chosen = chosen.name;
    a.chosen_value = chosen.value;
  }
  return {std::move(a), false, "attribution: " + attribution.reason};
}

}  // namespace soilcal::service
