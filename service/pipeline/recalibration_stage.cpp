// Stage 7 (recal): the chosen effect at three values around its attributed one, on the seeds its
// evidence was weighed on (the last effects stage's), its curves per normal stress fitted to the
// seed means, and its value solved on the joint misfit of both tests (NLopt), with the misfit's
// profile interval and the seeds' scatter the curves were weighed by.
#include <algorithm>
#include <cmath>

#include "doe/effect_attribution.hpp"
#include "service/pipeline/effect_catalogue.hpp"
#include "service/pipeline/validation_common.hpp"

namespace soilcal::service {
using nlohmann::json;
using namespace validation;

namespace {

// Three values around the attributed one, the attributed one among them (the evidence's best
// estimate: a design centred elsewhere fits a curve that may not pass near it); an end beyond
// the candidate's range is cut to it, and a value on a bound gets two neighbours inside.
std::vector<double> design_values(const EffectCandidate& c, double v) {
  const bool m = c.multiplicative;
  const double lower = m ? c.design_floor : c.lower, step = 0.1 * (c.upper - c.lower);
  const double centre = std::clamp(v, lower, c.upper);
  auto down = [&](double x, double k) { return std::max(lower, m ? x * std::pow(0.7, k) : x - k * step); };
  auto up = [&](double x, double k) { return std::min(c.upper, m ? x * std::pow(1.4, k) : x + k * step); };
  std::vector<double> values{down(centre, 1), centre, up(centre, 1)};
  if (values.front() == centre) values.push_back(up(centre, 2));
  if (values.back() == centre) values.push_back(down(centre, 2));
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end(), same_value), values.end());
  return values;
}

struct EffectPoint {
  std::vector<double> shear_kPa;  ///< per level
  double aor_deg = 0;
};

// The design's own runs, per value.
std::map<double, Responses> design_responses(const RecalibrationDesign& design, const Runs& runs) {
  std::map<double, Responses> out;
  for (double v : design.values)
    out[v] = responses(runs, [&](const json& k) { return same_value(k.at("value").get<double>(), v); });
  return out;
}

// The design's own points, and the candidate's signature values near them (same seeds).
std::map<double, EffectPoint> fit_points(const EffectCandidate& c, const std::map<double, Responses>& own,
                                         std::size_t levels, const EffectsAnalysis& effects) {
  std::map<double, EffectPoint> points;
  for (const auto& [v, r] : own) {
    const std::vector<double> row = r.mean_shear(levels);
    if (r.shear.size() != levels || row.empty() || r.aor.empty()) continue;
    points[v] = {row, r.mean_aor()};
  }
  if (points.size() < 2) return points;
  const double lo = points.begin()->first, hi = points.rbegin()->first;
  const doe::EffectSignature& sig = effects.signatures.at(c.name);
  for (std::size_t i = 0; i < sig.values.size(); ++i) {
    const double v = sig.values[i];
    const bool near =
        c.multiplicative ? (v >= lo / 2.5 && v <= hi * 2.5 && v > 0) : (v >= lo - (hi - lo) && v <= hi + (hi - lo));
    const bool known = std::any_of(points.begin(), points.end(), [&](const auto& p) { return same_value(p.first, v); });
    if (near && !known) points[v] = {sig.shear_kPa.at(i), sig.aor_deg.at(i)};
  }
  return points;
}

// The seeds' scatter about each design value's mean, pooled over the values (pure error); the
// signature's points are means without their seeds here, and share the design's seed count.
void add_pure_error(doe::EffectDesign& d, const std::map<double, Responses>& own, std::size_t levels) {
  std::vector<std::vector<std::vector<double>>> shear(levels);
  std::vector<std::vector<double>> aor;
  for (const auto& [v, r] : own) {
    for (const auto& [j, ys] : r.shear)
      if (static_cast<std::size_t>(j) < levels) shear[static_cast<std::size_t>(j)].push_back(ys);  // j >= 0
    aor.push_back(r.aor);
  }
  for (const auto& groups : shear) d.shear_point_variance.push_back(doe::pooled_point_variance(groups));
  d.aor_point_variance = doe::pooled_point_variance(aor);
}

doe::EffectMeasurement effect_measurement(const ShearValidation& ds) {
  doe::EffectMeasurement m;
  for (const auto& l : ds.before.levels) m.shear_mean_kPa.push_back(l.measured_mean_kPa);
  m.shear_se_kPa = level_errors(ds.before);
  m.aor_mean_deg = ds.design.aor_target.mean;
  m.aor_sd_deg = aor_sd_floor(ds.design.aor_target);
  m.aor_replicates = static_cast<std::size_t>(std::max(1, ds.design.aor_target.n));  // 0: a target without n
  return m;
}

// What the stage keeps: the solution, its interval and the curves with the noise they were weighed by.
Recalibration record(const EffectCandidate& c, const doe::EffectDesign& d, const doe::EffectSolution& s,
                     const ParameterSet& base) {
  Recalibration r;
  r.candidate = c.name;
  r.parameter = c.parameter;
  r.value = s.value;
  r.value_interval = s.value_interval;
  r.predicted_shear_kPa = s.predicted_shear_kPa;
  r.predicted_aor_deg = s.predicted_aor_deg;
  r.misfit = s.misfit;
  r.misfit_df = s.misfit_df;
  r.misfit_p = s.misfit_p;
  r.aor_within_sd = s.aor_within_sd;
  r.at_bound = s.at_bound;
  r.fit_values = d.values;
  r.fit_aor_deg = d.aor_deg;
  r.fit_shear_kPa = d.shear_kPa;
  r.shear_point_variance = d.shear_point_variance;
  r.aor_point_variance = d.aor_point_variance;
  r.parameters = c.apply(base, s.value);
  return r;
}

}  // namespace

StagePlan plan_recalibration(const CampaignSpec& spec, const ShearValidation& ds, const EffectsAnalysis& effects) {
  const EffectCandidate& c = effect_candidate(effects.chosen.value());
  const RecalibrationDesign design{c.name, c.parameter, design_values(c, effects.chosen_value.value())};
  const auto& levels = ds.design.levels_kPa;
  const int n = effects.seeds.seeds;
  StagePlan plan{StageId{StageKind::recalibration}, design, {}};
  for (double x : design.values) {
    const ParameterSet params = c.apply(ds.design.parameters, x);
    for (std::size_t j = 0; j < levels.size(); ++j)
      plan.points.push_back(
          point({{"value", x}, {"level", j}}, params, shear_seeds(spec, j, n), shear_test(spec, levels[j])));
    plan.points.push_back(point({{"value", x}, {"level", -1}}, params, aor_seeds(spec, n), aor_test(spec)));
  }
  return plan;
}

Analysed<Recalibration> analyse_recalibration(const CampaignSpec&, const Runs& runs, const RecalibrationDesign& design,
                                              const ShearValidation& ds, const EffectsAnalysis& effects) {
  const EffectCandidate& c = effect_candidate(design.candidate);
  const std::size_t levels = ds.design.levels_kPa.size();
  const std::map<double, Responses> own = design_responses(design, runs);
  const std::map<double, EffectPoint> points = fit_points(c, own, levels, effects);
  if (points.size() < 2) return analysis_failed<Recalibration>("recalibration: fewer than 2 design values finished");
  // The design's AoR is the mean of the evidence's seeds; shift it by the base model's (mean of
  // all its replicates - mean of those seeds).
  const double aor_shift = ds.aor_base().mean - effects.base_aor_mean_deg;
  doe::EffectDesign d;
  d.parameter = c.parameter;
  d.log_scale = c.log_scale;
  for (const auto& [v, p] : points) {
    d.values.push_back(v);
    d.shear_kPa.push_back(p.shear_kPa);
    d.aor_deg.push_back(p.aor_deg + aor_shift);
  }
  if (d.values.size() < 3)
    return analysis_failed<Recalibration>("recalibration: fewer than 3 values of " + c.parameter + " to fit");
  add_pure_error(d, own, levels);
  const doe::EffectSolution s = doe::solve_effect(d, effect_measurement(ds));
  Recalibration r = record(c, d, s, ds.design.parameters);
  const std::string message = "recalibration: " + c.parameter + " = " + std::to_string(s.value) + " (" +
                              std::to_string(s.value_interval.low) + " - " + std::to_string(s.value_interval.high) +
                              ")" + (s.at_bound ? " (at the design edge)" : "");
  return {std::move(r), false, message};
}

}  // namespace soilcal::service
