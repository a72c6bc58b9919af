// Stage 1: Plackett-Burman screening of every factor on the response (Liu et al. 2023, Sec. 2.6,
// Table 2).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "doe/anova.hpp"
#include "doe/designs/plackett_burman.hpp"
#include "doe/error_term.hpp"
#include "doe/power.hpp"
#include "service/json/doe_json.hpp"
#include "service/pipeline/screening_dataset.hpp"

namespace soilcal::service {
using nlohmann::json;

std::vector<doe::Factor> doe_factors(const CampaignSpec& spec) {
  std::vector<doe::Factor> f;
  for (const auto& s : spec.factors) f.push_back({s.symbol, s.low, s.high, "", s.log_scale});
  return f;
}

StagePlan plan_screening(const CampaignSpec& spec, std::optional<int> replicates, int attempt) {
  const auto factors = doe_factors(spec);
  std::vector<std::string> symbols;
  for (const auto& f : factors) symbols.push_back(f.name);
  const doe::Design d = doe::plackett_burman(symbols, spec.pb.runs, spec.pb.center_points);
  const StageId id{StageKind::screening, attempt};
  StagePlan plan{id, design_to_json(d, factors), {}};
  for (int i = 0; i < d.runs(); ++i) {
    json coded = json::object();
    std::map<std::string, double> natural;
    for (std::size_t j = 0; j < factors.size(); ++j) {
      const double c = d.coded(i, static_cast<Eigen::Index>(j));
      coded[factors[j].name] = c;
      natural[spec.factors[j].parameter] = factors[j].to_natural(c);
    }
    plan.points.push_back({coded.dump(), parameter_set(spec, natural).dump(),
                           replicate_seeds(spec.seed, seed_key(id), i, replicates.value_or(spec.pb.replicates))});
  }
  return plan;
}

doe::Dataset screening_dataset(const CampaignSpec& spec, const Runs& runs, std::vector<double>* center_responses) {
  std::vector<std::string> symbols;
  for (const auto& f : spec.factors) symbols.push_back(f.symbol);
  // The main-effects model is fitted to the factorial runs; centre runs measure curvature.
  std::vector<std::pair<Eigen::VectorXd, double>> factorial;
  for (const auto& r : runs) {
    if (!finished_ok(r)) continue;
    const auto coded = coded_values(r);
    Eigen::VectorXd x(static_cast<Eigen::Index>(symbols.size()));
    for (std::size_t j = 0; j < symbols.size(); ++j) x(static_cast<Eigen::Index>(j)) = coded.at(symbols[j]);
    if (x.cwiseAbs().maxCoeff() == 0) {
      if (center_responses) center_responses->push_back(*r.response);
    } else {
      factorial.emplace_back(x, *r.response);
    }
  }
  const auto n = static_cast<Eigen::Index>(factorial.size());
  doe::Dataset data{symbols, Eigen::MatrixXd(n, static_cast<Eigen::Index>(symbols.size())), Eigen::VectorXd(n),
                    "response"};
  for (Eigen::Index i = 0; i < n; ++i) {
    data.x.row(i) = factorial[static_cast<std::size_t>(i)].first.transpose();
    data.y(i) = factorial[static_cast<std::size_t>(i)].second;
  }
  return data;
}

namespace {

// Effects (high minus low = 2 x coded coefficient), most significant first (the Pareto chart).
std::vector<ScreeningEffect> ranked_effects(const CampaignSpec& spec, const std::vector<doe::Coefficient>& tested) {
  std::vector<ScreeningEffect> effects;
  for (const auto& c : tested) {
    if (c.name == "intercept") continue;
    const auto f =
        std::find_if(spec.factors.begin(), spec.factors.end(), [&](const FactorSpec& s) { return s.symbol == c.name; });
    const bool finite = std::isfinite(c.p);
    effects.push_back({c.name, f->parameter, 2 * c.estimate, c.t, finite ? std::optional<double>(c.p) : std::nullopt,
                       finite && c.p < spec.pb.alpha});
  }
  // NaN p (no residual df) compares false, as it did before p became optional.
  const auto p = [](const ScreeningEffect& e) { return e.p.value_or(std::nan("")); };
  std::sort(effects.begin(), effects.end(), [&](const auto& a, const auto& b) { return p(a) < p(b); });
  return effects;
}

// Replicates of the most replicated factorial point (the design replicates every point alike).
int replicates_of(const doe::Dataset& data) {
  const std::vector<int> group = doe::replicate_groups(data.x);
  std::map<int, int> count;
  int most = 0;
  for (int g : group) most = std::max(most, ++count[g]);
  return std::max(most, 1);
}

// Runs whose column stood instead of forming a heap (the rig's `column_stands`).
int standing_columns(const Runs& runs) {
  int n = 0;
  for (const auto& r : runs) {
    if (!finished_ok(r) || !r.result_json) continue;
    const json result = json::parse(*r.result_json, nullptr, false);
    n += result.is_object() && result.value("column_stands", false);
  }
  return n;
}

std::optional<Curvature> curvature_of(const std::vector<double>& center, const doe::Dataset& data) {
  if (center.empty()) return std::nullopt;
  double cm = 0;
  for (double c : center) cm += c / static_cast<double>(center.size());
  return Curvature{cm, data.y.mean(), cm - data.y.mean()};
}

}  // namespace

Analysed<ScreeningAnalysis> analyse_screening(const CampaignSpec& spec, const Runs& runs) {
  std::vector<double> center;
  const doe::Dataset data = screening_dataset(spec, runs, &center);
  try {
    const doe::Fit fit = doe::fit_least_squares(data, doe::model_terms("linear", data.factor_names));
    const doe::Anova anova = doe::anova(data, fit);
    const doe::ErrorTerm error = doe::error_term(anova, spec.pb.alpha);
    ScreeningAnalysis a;
    a.regression = analysis_to_json(fit, anova);
    a.residual_sd = anova.std_dev;
    a.runs = fit.n;
    a.error_term = error.source;
    a.error_sd = error.sd;
    a.error_df = error.df;
    a.lack_of_fit_p = error.lack_of_fit_p;
    a.replicates = replicates_of(data);
    a.standing_columns = standing_columns(runs);
    a.effects = ranked_effects(spec, doe::tested_against(fit, error));
    for (const auto& e : a.effects) a.significant_count += e.significant;
    // Forward: the most significant factors, at most max_factors, at least 2 (a surface needs 2).
    const int forward = std::clamp(a.significant_count, 2, spec.pb.max_factors);
    for (int i = 0; i < forward && i < static_cast<int>(a.effects.size()); ++i)
      a.selected.push_back(a.effects[static_cast<std::size_t>(i)].symbol);
    if (a.significant_count < 2)
      a.note = "fewer than 2 factors significant at alpha = " + std::to_string(spec.pb.alpha) +
               "; the 2 strongest go forward";
    a.curvature = curvature_of(center, data);
    if (error.df >= 1 && std::isfinite(error.sd))
      a.detectable_effect_deg = doe::minimum_detectable_effect(error.sd, fit.n, error.df, spec.pb.alpha, 0.8);
    std::string names;
    for (const auto& s : a.selected) names += (names.empty() ? "" : ", ") + s;
    char detect[160] = "";
    if (a.detectable_effect_deg)
      std::snprintf(detect, sizeof detect,
                    "; %d replicates detect %.2f deg (80 %% power) against the %s (sd %.2f, %d df)", a.replicates,
                    *a.detectable_effect_deg, error.source == "residual" ? "residual" : "pure error", error.sd,
                    error.df);
    std::string standing;
    if (a.standing_columns > 0) {
      standing = "; " + std::to_string(a.standing_columns) +
                 " runs kept the column standing (no heap: the angle saturates, its scatter is in the error)";
      a.note = a.note ? *a.note + standing : standing.substr(2);
    }
    const std::string message = "screening: " + std::to_string(a.significant_count) +
                                " significant factors; forward: " + names + detect + standing;
    return {std::move(a), false, message};
  } catch (const std::exception& e) {
    return analysis_failed<ScreeningAnalysis>(std::string("screening analysis failed: ") + e.what());
  }
}

std::optional<StagePlan> plan_more_screening_replicates(const CampaignSpec& spec, const ScreeningAnalysis& a,
                                                        int attempt) {
  // Only a screening the pilot sized: without a pilot the replicates are the spec's (the quick
  // preset's smoke test keeps its one replicate).
  if (spec.pilot.replicates == 0 || attempt > 3 || !a.detectable_effect_deg ||
      *a.detectable_effect_deg <= spec.pb.detectable_deg)
    return std::nullopt;
  const ScreeningSizing z = size_screening(spec, a.error_sd);
  if (z.replicates <= a.replicates) return std::nullopt;
  return plan_screening(spec, z.replicates, attempt);
}

}  // namespace soilcal::service
