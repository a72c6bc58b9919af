// Stages 5-8: direct shear validation, residual attribution, recalibration of the added effect,
// confirmation (see validation_stage.hpp).
#include "service/pipeline/validation_stage.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "doe/effect_attribution.hpp"
#include "doe/shear_envelope.hpp"
#include "service/pipeline/effect_catalogue.hpp"

namespace soilcal::service {
using nlohmann::json;

namespace {

json shear_test(const CampaignSpec& spec, double sigma_kPa) {
  return {{"rig", "shear"}, {"preset", spec.preset}, {"normal_stress_kPa", sigma_kPa}};
}
json aor_test(const CampaignSpec& spec) { return {{"rig", "aor"}, {"preset", spec.preset}}; }

store::NewPoint point(const json& coded, const json& params, std::vector<std::int64_t> seeds, const json& test) {
  return {coded.dump(), params.dump(), std::move(seeds), test.dump()};
}

std::int64_t shear_seed(const CampaignSpec& spec, std::size_t level, int replicate) {
  return static_cast<std::int64_t>(run_seed(spec.seed, "ds", static_cast<int>(level), replicate));
}
std::int64_t aor_seed(const CampaignSpec& spec, int replicate) {
  return static_cast<std::int64_t>(run_seed(spec.seed, "ds_aor", 0, replicate));
}

json mean_sd(const std::vector<double>& v) {
  double mean = 0, ss = 0;
  for (double x : v) mean += x / static_cast<double>(v.size());
  for (double x : v) ss += (x - mean) * (x - mean);
  return {{"mean", mean}, {"sd", v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0}, {"n", v.size()},
          {"values", v}};
}

std::vector<double> levels_of(const json& ds) { return ds.at("levels_kPa").get<std::vector<double>>(); }

std::vector<doe::StrengthObservation> observations(const json& points) {
  std::vector<doe::StrengthObservation> out;
  for (const auto& p : points) out.push_back({p.at(0).get<double>(), p.at(1).get<double>()});
  return out;
}

/// Finished shear runs by level index and AoR runs (level -1) among `runs` whose coded point
/// matches `select`.
struct Responses {
  std::map<int, std::vector<double>> shear;
  std::vector<double> aor;
};
template <class Select>
Responses responses(const std::vector<store::RunRecord>& runs, Select select) {
  Responses r;
  for (const auto& run : runs) {
    if (run.status != "done" || !run.response) continue;
    const json coded = json::parse(run.coded_json);
    if (!select(coded)) continue;
    const int level = coded.value("level", -1);
    if (level < 0) r.aor.push_back(*run.response);
    else r.shear[level].push_back(*run.response);
  }
  return r;
}

json envelope_json(const doe::MohrCoulombEstimate& m) {
  return {{"cohesion_kPa", m.cohesion_kPa}, {"cohesion_se_kPa", m.cohesion_se_kPa}, {"tan_phi", m.tan_phi},
          {"friction_angle_deg", m.friction_angle_deg}, {"r2", m.r2}, {"n", m.n}};
}

json comparison_json(const doe::EnvelopeComparison& c) {
  json levels = json::array();
  for (const auto& l : c.levels)
    levels.push_back({{"normal_stress_kPa", l.normal_stress_kPa}, {"measured_mean_kPa", l.measured_mean_kPa},
                      {"measured_sd_kPa", l.measured_sd_kPa}, {"measured_n", l.measured_n},
                      {"simulated_mean_kPa", l.simulated_mean_kPa}, {"simulated_sd_kPa", l.simulated_sd_kPa},
                      {"simulated_n", l.simulated_n}, {"residual_kPa", l.residual_kPa},
                      {"standard_error_kPa", l.standard_error_kPa}, {"relative_error", l.relative_error}, {"p", l.p},
                      {"significant", l.significant}});
  return {{"measured_envelope", envelope_json(c.measured)},
          {"simulated_envelope", envelope_json(c.simulated)},
          {"cohesion_offset_kPa", c.cohesion_offset_kPa}, {"cohesion_offset_se_kPa", c.cohesion_offset_se_kPa},
          {"cohesion_offset_p", c.cohesion_offset_p}, {"slope_offset", c.slope_offset},
          {"slope_offset_se", c.slope_offset_se}, {"slope_offset_p", c.slope_offset_p},
          {"joint_F", c.joint_F}, {"joint_p", c.joint_p}, {"df_residual", c.df_residual},
          {"levels", levels}, {"rmse_kPa", c.rmse_kPa}, {"max_relative_error", c.max_relative_error},
          {"significant", c.significant}, {"alpha", c.alpha}};
}

/// Simulated observations and the comparison with the measured points of the ds analysis.
json compare(const CampaignSpec& spec, const json& ds, const Responses& r, json& simulated_points) {
  const auto levels = levels_of(ds);
  std::vector<doe::StrengthObservation> sim;
  simulated_points = json::array();
  for (const auto& [j, values] : r.shear)
    for (double v : values) {
      sim.push_back({levels.at(static_cast<std::size_t>(j)), v});
      simulated_points.push_back({levels.at(static_cast<std::size_t>(j)), v});
    }
  return comparison_json(doe::compare_envelopes(observations(ds.at("measured_points")), sim, spec.validate.alpha));
}

/// Standard error of each level's residual; never 0 (a level without scatter gets 1 % of its mean).
std::vector<double> level_errors(const json& comparison) {
  std::vector<double> se;
  for (const auto& l : comparison.at("levels"))
    se.push_back(std::max(l.at("standard_error_kPa").get<double>(), 0.01 * std::abs(l.at("measured_mean_kPa").get<double>()) + 1e-6));
  return se;
}

StageAnalysis failed(const std::string& message) {
  StageAnalysis a;
  a.failed = true;
  a.message = message;
  a.analysis = {{"error", message}};
  return a;
}

}  // namespace

bool can_validate(const CampaignSpec& spec, const Measurements& measured) {
  return spec.validate.enabled && measured.direct_shear.size() >= 2;
}

// ---- ds ----

StagePlan plan_ds(const CampaignSpec& spec, const ValidationStart& start) {
  std::vector<ShearLevel> levels = start.measured.direct_shear;
  std::sort(levels.begin(), levels.end(), [](const auto& a, const auto& b) { return a.normal_stress_kPa < b.normal_stress_kPa; });
  json measured_points = json::array(), levels_kPa = json::array();
  for (const auto& l : levels) {
    levels_kPa.push_back(l.normal_stress_kPa);
    for (double t : l.shear_strength_kPa) measured_points.push_back({l.normal_stress_kPa, t});
  }
  json aor_target = start.measured.aor_deg.size() >= 2
                        ? mean_sd(start.measured.aor_deg)
                        : json{{"mean", spec.target.mean_deg}, {"sd", spec.target.sd_deg}, {"n", spec.target.replicates}};
  StagePlan plan{"ds",
                 {{"parameters", start.parameters}, {"levels_kPa", levels_kPa}, {"measured_points", measured_points},
                  {"aor_target", aor_target}, {"aor_base", start.aor ? *start.aor : json(nullptr)}},
                 {}};
  for (std::size_t j = 0; j < levels.size(); ++j) {
    std::vector<std::int64_t> seeds;
    for (int r = 0; r < spec.validate.replicates; ++r) seeds.push_back(shear_seed(spec, j, r));
    plan.points.push_back(point({{"role", "ds"}, {"level", j}, {"normal_stress_kPa", levels[j].normal_stress_kPa}},
                                start.parameters, seeds, shear_test(spec, levels[j].normal_stress_kPa)));
  }
  if (!start.aor) {
    std::vector<std::int64_t> seeds;
    for (int r = 0; r < spec.validate.aor_replicates; ++r) seeds.push_back(aor_seed(spec, r));
    plan.points.push_back(point({{"role", "aor"}, {"level", -1}}, start.parameters, seeds, aor_test(spec)));
  }
  return plan;
}

StageAnalysis analyze_ds(const CampaignSpec& spec, const std::vector<store::RunRecord>& runs, const json& design) {
  const Responses r = responses(runs, [](const json&) { return true; });
  if (r.shear.size() < 2) {
    // Say which stresses failed and why; overlapping spheres mean the set is too soft for them.
    std::string failed_levels, why;
    for (const auto& run : runs)
      if (run.status == "failed") {
        const json coded = json::parse(run.coded_json);
        const std::string level = coded.contains("normal_stress_kPa") ? std::to_string(static_cast<int>(coded["normal_stress_kPa"].get<double>())) : "AoR";
        if (failed_levels.find(level) == std::string::npos) failed_levels += (failed_levels.empty() ? "" : ", ") + level;
        if (run.error && run.error->find("overlap") != std::string::npos)
          why = "; the spheres overlap beyond the engine's limit: the calibrated shear modulus is too soft for these "
                "stresses (the paper raised it to 3e7 Pa for its DS test: give it in calibrated_parameters or fixed)";
      }
    return failed("direct shear validation: fewer than 2 normal stresses simulated (failed at " +
                  (failed_levels.empty() ? std::string("none") : failed_levels) + " kPa" + why + ")");
  }
  StageAnalysis out;
  json simulated_points;
  out.analysis = design;
  out.analysis.erase("aor_base");
  try {
    out.analysis["before"] = compare(spec, design, r, simulated_points);
  } catch (const std::exception& e) {
    return failed(std::string("direct shear validation: ") + e.what());
  }
  out.analysis["simulated_points"] = simulated_points;
  json aor_base = design.at("aor_base");
  if (aor_base.is_null()) {
    if (r.aor.empty()) return failed("direct shear validation: no AoR run of the calibrated set finished");
    aor_base = mean_sd(r.aor);
  }
  out.analysis["aor_base"] = aor_base;
  const json& b = out.analysis["before"];
  const bool significant = b.at("significant").get<bool>();
  out.analysis["significant"] = significant;
  char line[256];
  std::snprintf(line, sizeof line,
                "direct shear validation: RMSE %.2f kPa, cohesion offset %.2f kPa (p = %.3g), slope offset %.3f (p = %.3g): %s",
                b.at("rmse_kPa").get<double>(), b.at("cohesion_offset_kPa").get<double>(), b.at("cohesion_offset_p").get<double>(),
                b.at("slope_offset").get<double>(), b.at("slope_offset_p").get<double>(),
                significant ? "significant residual" : "no significant residual");
  out.message = line;
  return out;
}

// ---- effects ----

StagePlan plan_effects(const CampaignSpec& spec, const json& ds) {
  const json base = ds.at("parameters");
  const auto levels = levels_of(ds);
  StagePlan plan{"effects", {{"candidates", spec.validate.candidates}}, {}};
  auto add_set = [&](const std::string& candidate, double value, const json& params) {
    for (std::size_t j = 0; j < levels.size(); ++j)
      plan.points.push_back(point({{"candidate", candidate}, {"value", value}, {"level", j}}, params, {shear_seed(spec, j, 0)},
                                  shear_test(spec, levels[j])));
    plan.points.push_back(point({{"candidate", candidate}, {"value", value}, {"level", -1}}, params, {aor_seed(spec, 0)},
                                aor_test(spec)));
  };
  add_set("base", 0.0, base);  // the ds runs with the first seeds: reused from the cache
  for (const auto& name : spec.validate.candidates) {
    const EffectCandidate& c = effect_candidate(name);
    const double b = c.value_in(base);
    json values = json::array();
    for (double v : c.signature_values(base)) {
      values.push_back(v);
      if (v != b) add_set(name, v, c.apply(base, v));
    }
    plan.design["values"][name] = values;
  }
  return plan;
}

StageAnalysis analyze_effects(const CampaignSpec& spec, const std::vector<store::RunRecord>& runs, const json& ds) {
  const json base = ds.at("parameters");
  const auto levels = levels_of(ds);
  const Responses base_r = responses(runs, [](const json& c) { return c.at("candidate") == "base"; });
  if (base_r.shear.size() != levels.size() || base_r.aor.empty())
    return failed("effects: the base runs did not all finish");
  std::vector<doe::EffectSignature> signatures;
  json table = json::object(), skipped = json::array();
  for (const auto& name : spec.validate.candidates) {
    const EffectCandidate& c = effect_candidate(name);
    doe::EffectSignature s{name, c.parameter, c.log_scale, {}, 0, {}, {}};
    const double b = c.value_in(base);
    bool complete = true;
    for (double v : c.signature_values(base)) {
      const Responses r = v == b ? base_r : responses(runs, [&](const json& k) {
        return k.at("candidate") == name && std::abs(k.at("value").get<double>() - v) <= 1e-12 * std::max(1.0, std::abs(v));
      });
      if (r.shear.size() != levels.size() || r.aor.empty()) {
        complete = false;
        break;
      }
      if (v == b) s.base_index = s.values.size();
      s.values.push_back(v);
      std::vector<double> row;
      for (std::size_t j = 0; j < levels.size(); ++j) row.push_back(r.shear.at(static_cast<int>(j)).front());
      s.shear_kPa.push_back(row);
      s.aor_deg.push_back(r.aor.front());
    }
    if (!complete) {
      skipped.push_back(name);
      continue;
    }
    table[name] = {{"parameter", s.parameter}, {"log_scale", s.log_scale}, {"values", s.values},
                   {"base_index", s.base_index}, {"shear_kPa", s.shear_kPa}, {"aor_deg", s.aor_deg}};
    signatures.push_back(std::move(s));
  }
  if (signatures.empty()) return failed("effects: no candidate's signature finished");
  const json& before = ds.at("before");
  doe::ResidualTarget t;
  t.normal_stress_kPa = levels;
  for (const auto& l : before.at("levels")) t.residual_kPa.push_back(l.at("residual_kPa").get<double>());
  t.standard_error_kPa = level_errors(before);
  t.aor_base_deg = ds.at("aor_base").at("mean").get<double>();
  t.aor_target_deg = ds.at("aor_target").at("mean").get<double>();
  t.aor_sd_deg = std::max(ds.at("aor_target").at("sd").get<double>(), 0.1);
  const doe::Attribution a = doe::attribute_residual(t, signatures, spec.validate.min_explained_fraction);
  json candidates = json::array();
  for (const auto& k : a.candidates)
    candidates.push_back({{"name", k.name}, {"parameter", k.parameter}, {"value", k.value}, {"base_value", k.base_value},
                          {"explained_fraction", k.explained_fraction}, {"rmse_before_kPa", k.rmse_before_kPa},
                          {"rmse_after_kPa", k.rmse_after_kPa}, {"aor_predicted_deg", k.aor_predicted_deg},
                          {"aor_within_sd", k.aor_within_sd}, {"residual_after_kPa", k.residual_after_kPa}});
  StageAnalysis out;
  out.analysis = {{"candidates", candidates}, {"signatures", table}, {"skipped", skipped}, {"reason", a.reason},
                  {"base_aor_seed0_deg", base_r.aor.front()},
                  {"chosen", a.chosen >= 0 ? json(a.candidates[static_cast<std::size_t>(a.chosen)].name) : json(nullptr)}};
  if (a.chosen >= 0) out.analysis["chosen_value"] = a.candidates[static_cast<std::size_t>(a.chosen)].value;
  out.message = "attribution: " + a.reason;
  return out;
}

// ---- recal ----

StagePlan plan_recal(const CampaignSpec& spec, const json& ds, const json& effects) {
  const EffectCandidate& c = effect_candidate(effects.at("chosen").get<std::string>());
  const double v = effects.at("chosen_value").get<double>();
  const json base = ds.at("parameters");
  const auto levels = levels_of(ds);
  std::vector<double> values;
  // Three values around the attributed one; at a bound the design moves inside rather than
  // collapse onto it.
  if (c.log_scale || c.name == "bonds") {
    const double floor = c.name == "bonds" ? c.upper / 100 : c.lower;
    const double centre = std::clamp(v, floor / 0.7, c.upper / 1.4);
    for (double f : {0.7, 1.0, 1.4}) values.push_back(centre * f);
  } else {
    const double step = 0.1 * (c.upper - c.lower);
    const double centre = std::clamp(v, c.lower + step, c.upper - step);
    for (double f : {-1.0, 0.0, 1.0}) values.push_back(centre + f * step);
  }
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  StagePlan plan{"recal", {{"candidate", c.name}, {"parameter", c.parameter}, {"values", values}}, {}};
  for (double x : values) {
    const json params = c.apply(base, x);
    for (std::size_t j = 0; j < levels.size(); ++j)
      plan.points.push_back(point({{"value", x}, {"level", j}}, params, {shear_seed(spec, j, 0)}, shear_test(spec, levels[j])));
    plan.points.push_back(point({{"value", x}, {"level", -1}}, params, {aor_seed(spec, 0)}, aor_test(spec)));
  }
  return plan;
}

StageAnalysis analyze_recal(const CampaignSpec&, const std::vector<store::RunRecord>& runs, const json& design,
                            const json& ds, const json& effects) {
  const EffectCandidate& c = effect_candidate(design.at("candidate").get<std::string>());
  const auto levels = levels_of(ds);
  const auto values = design.at("values").get<std::vector<double>>();
  // The fit uses the design and the candidate's signature values near it (same seeds).
  std::map<double, std::pair<std::vector<double>, double>> points;  // value -> (shear per level, AoR)
  for (double v : values) {
    const Responses r = responses(runs, [&](const json& k) { return std::abs(k.at("value").get<double>() - v) <= 1e-12 * std::max(1.0, v); });
    if (r.shear.size() != levels.size() || r.aor.empty()) continue;
    std::vector<double> row;
    for (std::size_t j = 0; j < levels.size(); ++j) row.push_back(r.shear.at(static_cast<int>(j)).front());
    points[v] = {row, r.aor.front()};
  }
  if (points.size() < 2) return failed("recalibration: fewer than 2 design values finished");
  const double lo = points.begin()->first, hi = points.rbegin()->first;
  const json& sig = effects.at("signatures").at(c.name);
  const auto sig_values = sig.at("values").get<std::vector<double>>();
  for (std::size_t i = 0; i < sig_values.size(); ++i) {
    const double v = sig_values[i];
    const bool near = c.log_scale || c.name == "bonds" ? (v >= lo / 2.5 && v <= hi * 2.5 && v > 0)
                                                       : (v >= lo - (hi - lo) && v <= hi + (hi - lo));
    if (near && !points.count(v))
      points[v] = {sig.at("shear_kPa").at(i).get<std::vector<double>>(), sig.at("aor_deg").at(i).get<double>()};
  }
  // The design's AoR is one seed's; shift it by the base model's (mean of replicates - seed 0).
  const double aor_shift = ds.at("aor_base").at("mean").get<double>() - effects.at("base_aor_seed0_deg").get<double>();
  doe::EffectDesign d{c.parameter, c.log_scale, {}, {}, {}};
  for (const auto& [v, p] : points) {
    d.values.push_back(v);
    d.shear_kPa.push_back(p.first);
    d.aor_deg.push_back(p.second + aor_shift);
  }
  if (d.values.size() < 3) return failed("recalibration: fewer than 3 values of " + c.parameter + " to fit");
  doe::EffectMeasurement m;
  for (const auto& l : ds.at("before").at("levels")) m.shear_mean_kPa.push_back(l.at("measured_mean_kPa").get<double>());
  m.shear_se_kPa = level_errors(ds.at("before"));
  m.aor_mean_deg = ds.at("aor_target").at("mean").get<double>();
  m.aor_sd_deg = std::max(ds.at("aor_target").at("sd").get<double>(), 0.1);
  const doe::EffectSolution s = doe::solve_effect(d, m);
  StageAnalysis out;
  out.analysis = {{"candidate", c.name}, {"parameter", c.parameter}, {"value", s.value},
                  {"predicted_shear_kPa", s.predicted_shear_kPa}, {"predicted_aor_deg", s.predicted_aor_deg},
                  {"misfit", s.misfit}, {"aor_within_sd", s.aor_within_sd}, {"at_bound", s.at_bound},
                  {"fit_values", d.values}, {"fit_shear_kPa", d.shear_kPa}, {"fit_aor_deg", d.aor_deg},
                  {"parameters", c.apply(ds.at("parameters"), s.value)}};
  out.message = "recalibration: " + c.parameter + " = " + std::to_string(s.value) + (s.at_bound ? " (at the design edge)" : "");
  return out;
}

// ---- confirm ----

StagePlan plan_confirm(const CampaignSpec& spec, const json& ds, const json& recal) {
  const json params = recal.at("parameters");
  const auto levels = levels_of(ds);
  StagePlan plan{"confirm", {{"parameters", params}}, {}};
  for (std::size_t j = 0; j < levels.size(); ++j) {
    std::vector<std::int64_t> seeds;
    for (int r = 0; r < spec.validate.confirm_replicates; ++r) seeds.push_back(shear_seed(spec, j, r));
    plan.points.push_back(point({{"level", j}}, params, seeds, shear_test(spec, levels[j])));
  }
  std::vector<std::int64_t> seeds;
  for (int r = 0; r < spec.validate.aor_replicates; ++r) seeds.push_back(aor_seed(spec, r));
  plan.points.push_back(point({{"level", -1}}, params, seeds, aor_test(spec)));
  return plan;
}

StageAnalysis analyze_confirm(const CampaignSpec& spec, const std::vector<store::RunRecord>& runs, const json& design,
                              const json& ds) {
  const Responses r = responses(runs, [](const json&) { return true; });
  if (r.shear.size() < 2 || r.aor.empty()) return failed("confirmation: too few runs finished");
  StageAnalysis out;
  json simulated_points;
  try {
    out.analysis["after"] = compare(spec, ds, r, simulated_points);
  } catch (const std::exception& e) {
    return failed(std::string("confirmation: ") + e.what());
  }
  out.analysis["simulated_points"] = simulated_points;
  out.analysis["aor"] = mean_sd(r.aor);
  out.analysis["parameters"] = design.at("parameters");
  const double target = ds.at("aor_target").at("mean").get<double>(), sd = ds.at("aor_target").at("sd").get<double>();
  out.analysis["aor_within_sd"] = std::abs(out.analysis["aor"]["mean"].get<double>() - target) <= sd;
  char line[200];
  std::snprintf(line, sizeof line, "confirmation: direct shear RMSE %.2f -> %.2f kPa, AoR %.2f deg (target %.2f +- %.2f)",
                ds.at("before").at("rmse_kPa").get<double>(), out.analysis["after"]["rmse_kPa"].get<double>(),
                out.analysis["aor"]["mean"].get<double>(), target, sd);
  out.message = line;
  return out;
}

// ---- report ----

json validation_report(const json& ds, const json& effects, const json& recal, const json& confirm) {
  if (ds.is_null()) return nullptr;
  auto test_errors = [](const json& cmp) {
    return json{{"rmse_kPa", cmp.at("rmse_kPa")}, {"max_relative_error", cmp.at("max_relative_error")},
                {"cohesion_kPa", cmp.at("simulated_envelope").at("cohesion_kPa")},
                {"friction_angle_deg", cmp.at("simulated_envelope").at("friction_angle_deg")},
                {"measured_cohesion_kPa", cmp.at("measured_envelope").at("cohesion_kPa")},
                {"measured_friction_angle_deg", cmp.at("measured_envelope").at("friction_angle_deg")},
                {"significant", cmp.at("significant")}, {"joint_p", cmp.at("joint_p")}, {"levels", cmp.at("levels")}};
  };
  const json& aor_target = ds.at("aor_target");
  auto aor_errors = [&](const json& aor) {
    const double m = aor.at("mean").get<double>(), t = aor_target.at("mean").get<double>();
    return json{{"mean_deg", m}, {"sd_deg", aor.at("sd")}, {"n", aor.at("n")}, {"error_deg", m - t},
                {"relative_error", (m - t) / t}, {"within_measured_sd", std::abs(m - t) <= aor_target.at("sd").get<double>()}};
  };
  json report{{"measured",
               {{"direct_shear_points", ds.at("measured_points")}, {"levels_kPa", ds.at("levels_kPa")},
                {"angle_of_repose", aor_target}}},
              {"before",
               {{"parameters", ds.at("parameters")},
                {"direct_shear", test_errors(ds.at("before"))},
                {"angle_of_repose", aor_errors(ds.at("aor_base"))},
                {"simulated_points", ds.at("simulated_points")},
                {"envelope_comparison", ds.at("before")}}},
              {"residual_significant", ds.at("significant")},
              {"added_effect", nullptr}};
  if (!effects.is_null()) {
    report["attribution"] = {{"candidates", effects.at("candidates")}, {"chosen", effects.at("chosen")},
                             {"reason", effects.at("reason")}, {"skipped", effects.at("skipped")}};
  }
  if (!recal.is_null()) {
    const EffectCandidate& c = effect_candidate(recal.at("candidate").get<std::string>());
    json params = json::object();
    for (const auto& [k, v] : recal.at("parameters").items())
      if (ds.at("parameters").value(k, json()) != v) params[k] = v;
    report["added_effect"] = {{"name", c.name}, {"description", c.description}, {"parameter", c.parameter},
                              {"value", recal.at("value")}, {"changed_parameters", params},
                              {"predicted_shear_kPa", recal.at("predicted_shear_kPa")},
                              {"predicted_aor_deg", recal.at("predicted_aor_deg")}, {"at_design_edge", recal.at("at_bound")}};
  }
  if (!confirm.is_null()) {
    report["after"] = {{"parameters", confirm.at("parameters")},
                       {"direct_shear", test_errors(confirm.at("after"))},
                       {"angle_of_repose", aor_errors(confirm.at("aor"))},
                       {"simulated_points", confirm.at("simulated_points")},
                       {"envelope_comparison", confirm.at("after")}};
    const double before = ds.at("before").at("rmse_kPa").get<double>(), after = confirm.at("after").at("rmse_kPa").get<double>();
    report["direct_shear_rmse_ratio"] = after > 0 ? before / after : 0.0;
  }
  return report;
}

}  // namespace soilcal::service
