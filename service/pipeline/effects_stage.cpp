// Stage 6 (effects): every candidate effect of the catalogue at its signature values, and the
// evidence for each in the residual of every measured test (Liu et al. 2023, Sec. 3.5: the
// missing bonds; doe/effect_evidence.hpp and docs/EVIDENCE.md: the model and the decision).
#include <algorithm>
#include <cmath>

#include "doe/effect_evidence.hpp"
#include "service/pipeline/effect_catalogue.hpp"
#include "service/pipeline/validation_common.hpp"

namespace soilcal::service {
using nlohmann::json;
using namespace validation;

namespace {

constexpr const char* kBase = "base";  // the coded name of the calibrated set's own runs

// A candidate's runs at one of its signature values.
struct ValueRuns {
  double value = 0;
  Responses responses;
};

// The candidate's runs at each signature value (the base value: the base runs); nullopt when a
// value's runs did not all finish.
std::optional<std::vector<ValueRuns>> value_runs(const EffectCandidate& c, const ShearValidation& ds, const Runs& runs,
                                                 const Responses& base_r) {
  const std::size_t levels = ds.design.levels_kPa.size();
  const double b = c.value_in(ds.design.parameters);
  std::vector<ValueRuns> out;
  for (double v : c.signature_values(ds.design.parameters)) {
    Responses r = v == b ? base_r : responses(runs, [&](const json& k) {
      return k.at("candidate") == c.name && same_value(k.at("value").get<double>(), v);
    });
    if (r.shear.size() != levels || r.mean_shear(levels).empty() || r.aor.empty()) return std::nullopt;
    out.push_back({v, std::move(r)});
  }
  return out;
}

std::size_t base_index(const EffectCandidate& c, const ShearValidation& ds, const std::vector<ValueRuns>& vr) {
  const double b = c.value_in(ds.design.parameters);
  for (std::size_t k = 0; k < vr.size(); ++k)
    if (vr[k].value == b) return k;
  return 0;
}

// The signature as seed means, which the recalibration fits beside its own runs on the same seeds.
doe::EffectSignature seed_mean_signature(const EffectCandidate& c, const ShearValidation& ds,
                                         const std::vector<ValueRuns>& vr) {
  doe::EffectSignature s{c.name, c.parameter, c.log_scale, {}, base_index(c, ds, vr), {}, {}};
  for (const auto& [v, r] : vr) {
    s.values.push_back(v);
    s.shear_kPa.push_back(r.mean_shear(ds.design.levels_kPa.size()));
    s.aor_deg.push_back(r.mean_aor());
  }
  return s;
}

// The signature the evidence weighs: every seed on every observable, seed j of each value paired
// with seed j of the base runs; a one-seed mean takes the calibrated set's seed sd there.
doe::CandidateSignature evidence_signature(const EffectCandidate& c, const ShearValidation& ds,
                                           const ObservableSet& set, const std::vector<ValueRuns>& vr) {
  std::vector<double> values, fallback_sd;
  std::vector<std::vector<std::vector<double>>> replicates;
  for (const auto& [v, r] : vr) {
    values.push_back(v);
    replicates.push_back(replicates_on(set, r));
  }
  for (const auto& o : set.observables)
    fallback_sd.push_back(o.simulated.n >= 2 && o.simulated.sd > 0 ? o.simulated.sd : o.measured.sd);
  return doe::signature_from_replicates(c.name, c.parameter, c.log_scale, values, base_index(c, ds, vr), replicates,
                                        fallback_sd, true);
}

// The spec's level, the campaign's seed for the bootstrap, and the midpoints between measured
// normal stresses as the extra stresses a separation may propose.
doe::EvidenceOptions evidence_options(const CampaignSpec& spec, const ObservableSet& set) {
  doe::EvidenceOptions o;
  o.alpha = spec.validate.alpha;
  o.seed = spec.seed;
  o.separation.shear_test = kShearTest;
  std::vector<double> sigma;
  for (const auto& obs : set.observables)
    if (obs.test == kShearTest) sigma.push_back(obs.normal_stress_kPa);
  for (std::size_t j = 1; j < sigma.size(); ++j)
    o.separation.extra_normal_stresses_kPa.push_back(0.5 * (sigma[j - 1] + sigma[j]));
  return o;
}

// The report for the page: the observables it refers to, the signatures, and per candidate the
// AoR it predicts against the measured one.
json evidence_json(const doe::EvidenceReport& report, const ObservableSet& set, const ShearValidation& ds,
                   const std::vector<doe::CandidateSignature>& signatures) {
  json e = report;
  e["observables"] = json::array();
  for (const auto& o : set.observables)
    e["observables"].push_back({{"test", o.test}, {"normal_stress_kPa", o.normal_stress_kPa}});
  e["signatures"] = json::object();
  for (const auto& s : signatures) e["signatures"][s.name] = s;
  const SampleStats& target = ds.design.aor_target;
  for (std::size_t i = 0; i < set.level.size(); ++i) {
    if (set.level[i] >= 0) continue;
    for (std::size_t c = 0; c < report.candidates.size(); ++c) {
      const double aor = ds.aor_base().mean + report.candidates[c].predicted_change.at(i);
      e["candidates"][c]["aor_predicted_deg"] = aor;
      e["candidates"][c]["aor_within_sd"] = std::abs(aor - target.mean) <= target.sd;
    }
  }
  return e;
}

// The candidates whose signature is not known well enough against the residual (doe's
// signature_precision: an SE above 1/3 of it) and the seeds per value that would fix that.
std::string precision_note(const doe::EvidenceReport& report) {
  std::string note;
  for (const auto& c : report.candidates)
    if (c.precision.too_noisy)
      note += (note.empty() ? "" : ", ") + c.name + " (SE/residual " +
              std::to_string(c.precision.worst_ratio).substr(0, 4) + " at " + c.precision.worst_test + ", " +
              std::to_string(c.precision.seeds_needed) + " seeds)";
  return note.empty() ? note : "; signatures too noisy: " + note + " (plan.validate.effect_seeds, max_effect_seeds)";
}

// Every candidate at each of its signature values on `seeds.seeds` seeds: the ds stage's first
// ones (shear_seeds, aor_seeds), so a later stage with more seeds finds its first runs cached.
StagePlan effects_plan(const CampaignSpec& spec, const ShearValidation& ds, StageId id, const EffectSeeds& seeds) {
  const ParameterSet& base = ds.design.parameters;
  const auto& levels = ds.design.levels_kPa;
  const int n = seeds.seeds;
  EffectsDesign design{spec.validate.candidates, {}, seeds};
  StagePlan plan{id, json(), {}};
  auto add_set = [&](const std::string& candidate, double value, const ParameterSet& params) {
    for (std::size_t j = 0; j < levels.size(); ++j)
      plan.points.push_back(point({{"candidate", candidate}, {"value", value}, {"level", j}}, params,
                                  shear_seeds(spec, j, n), shear_test(spec, levels[j])));
    plan.points.push_back(
        point({{"candidate", candidate}, {"value", value}, {"level", -1}}, params, aor_seeds(spec, n), aor_test(spec)));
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

// The contenders whose signature is too noisy to tell them apart (or the identified effect's,
// too noisy to pin its value), and the most seeds one needs. Unexplained already allows every
// candidate its signature's noise and rules each out anyway, so more seeds could only sharpen that.
std::pair<std::string, int> noisy_contenders(const EffectsAnalysis& last) {
  std::string names;
  int needed = 0;
  std::vector<std::string> noisy = last.contenders;
  if (last.outcome == doe::EvidenceOutcome::identified && last.chosen) noisy = {*last.chosen};
  else if (last.outcome != doe::EvidenceOutcome::undetermined) return {names, needed};
  for (const auto& name : noisy)
    if (const auto it = last.too_noisy.find(name); it != last.too_noisy.end()) {
      names += (names.empty() ? "" : ", ") + name;
      needed = std::max(needed, it->second);
    }
  return {names, needed};
}

}  // namespace

StagePlan plan_effects(const CampaignSpec& spec, const ShearValidation& ds) {
  const int n = spec.validate.effect_seeds;
  return effects_plan(
      spec, ds, StageId{StageKind::effects},
      {n, std::to_string(n) + " seed" + (n == 1 ? "" : "s") + " per value (plan.validate.effect_seeds)"});
}

std::optional<StagePlan> plan_more_effect_seeds(const CampaignSpec& spec, const ShearValidation& ds,
                                                const EffectsAnalysis& last, int attempt) {
  const auto [names, needed] = noisy_contenders(last);
  if (needed == 0) return std::nullopt;
  const StageId id{StageKind::effects, attempt};
  const int per_seed = static_cast<int>(effects_plan(spec, ds, id, {}).points.size());
  const int by_runs = spec.max_runs / per_seed;
  const int seeds = std::min({needed, spec.validate.max_effect_seeds, by_runs});
  if (seeds <= last.seeds.seeds) return std::nullopt;
  const std::string cap = seeds == needed    ? "as many as they need"
                          : seeds == by_runs ? "capped by plan.max_runs = " + std::to_string(spec.max_runs) + " (" +
                                                   std::to_string(per_seed) + " runs a seed)"
                                             : "capped by plan.validate.max_effect_seeds = " + std::to_string(seeds);
  const std::string before = std::to_string(last.seeds.seeds);
  const std::string why =
      last.chosen ? "identified on " + before + ", the signature of " + names + " too noisy to pin its value"
                  : "undetermined on " + before + ", the signatures of " + names + " too noisy to rule out or separate";
  const std::string reason = std::to_string(seeds) + " seeds per value (the first " + before +
                             " as before, from the cache): " + why + " (up to " + std::to_string(needed) +
                             " seeds needed); " + cap;
  return effects_plan(spec, ds, id, {seeds, reason});
}

Analysed<EffectsAnalysis> analyse_effects(const CampaignSpec& spec, const Runs& runs, const ShearValidation& ds,
                                          const EffectsDesign& design) {
  const Responses base_r = responses(runs, [](const json& c) { return c.at("candidate") == kBase; });
  if (base_r.shear.size() != ds.design.levels_kPa.size() || base_r.aor.empty())
    return analysis_failed<EffectsAnalysis>("effects: the base runs did not all finish");
  const ObservableSet set = observables(ds);
  EffectsAnalysis a;
  std::vector<doe::CandidateSignature> signatures;
  try {
    for (const auto& name : spec.validate.candidates) {
      const EffectCandidate& c = effect_candidate(name);
      const auto vr = value_runs(c, ds, runs, base_r);
      if (!vr) {
        a.skipped.push_back(name);
        continue;
      }
      a.signatures.emplace(name, seed_mean_signature(c, ds, *vr));
      signatures.push_back(evidence_signature(c, ds, set, *vr));
    }
    if (signatures.empty()) return analysis_failed<EffectsAnalysis>("effects: no candidate's signature finished");
    const doe::EvidenceReport report = doe::weigh_evidence(set.observables, signatures, evidence_options(spec, set));
    a.outcome = report.outcome;
    a.contenders = report.contenders;
    a.reason = report.reason + precision_note(report);
    a.seeds = design.seeds;
    for (const auto& c : report.candidates)
      if (c.precision.too_noisy) a.too_noisy[c.name] = c.precision.seeds_needed;
    a.evidence = evidence_json(report, set, ds, signatures);
    if (report.winner >= 0) {
      const auto& winner = report.candidates[static_cast<std::size_t>(report.winner)];
      a.chosen = winner.name;
      a.chosen_value = winner.value;
    }
  } catch (const std::exception& e) {
    return analysis_failed<EffectsAnalysis>(std::string("effects: ") + e.what());
  }
  a.base_aor_mean_deg = base_r.mean_aor();
  const std::string message =
      std::string("evidence: ") + doe::to_string(a.outcome) + ": " + a.reason + " [" + a.seeds.reason + "]";
  return {std::move(a), false, message};
}

}  // namespace soilcal::service
