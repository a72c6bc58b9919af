// Stage 1: Plackett-Burman screening of every factor on the response (paper Sec. 2.6, Table 2).
#include <algorithm>
#include <cmath>

#include "doe/anova.hpp"
#include "doe/designs/plackett_burman.hpp"
#include "service/json/doe_json.hpp"
#include "service/pipeline/stage_plan.hpp"

namespace soilcal::service {
using nlohmann::json;

std::vector<doe::Factor> doe_factors(const CampaignSpec& spec) {
  std::vector<doe::Factor> f;
  for (const auto& s : spec.factors) f.push_back({s.symbol, s.low, s.high, "", s.log_scale});
  return f;
}

StagePlan plan_screening(const CampaignSpec& spec) {
  const auto factors = doe_factors(spec);
  std::vector<std::string> symbols;
  for (const auto& f : factors) symbols.push_back(f.name);
  const doe::Design d = doe::plackett_burman(symbols, spec.pb.runs, spec.pb.center_points);
  StagePlan plan{"pb", design_to_json(d, factors), {}};
  for (int i = 0; i < d.runs(); ++i) {
    json coded = json::object();
    std::map<std::string, double> natural;
    for (std::size_t j = 0; j < factors.size(); ++j) {
      const double c = d.coded(i, static_cast<Eigen::Index>(j));
      coded[factors[j].name] = c;
      natural[spec.factors[j].parameter] = factors[j].to_natural(c);
    }
    store::NewPoint p{coded.dump(), parameter_set(spec, natural).dump(), {}};
    for (int r = 0; r < spec.pb.replicates; ++r)
      p.replicate_seeds.push_back(static_cast<std::int64_t>(run_seed(spec.seed, "pb", i, r)));
    plan.points.push_back(std::move(p));
  }
  return plan;
}

doe::Dataset screening_dataset(const CampaignSpec& spec, const std::vector<store::RunRecord>& runs,
                               std::vector<double>* center_responses) {
  std::vector<std::string> symbols;
  for (const auto& f : spec.factors) symbols.push_back(f.symbol);
  // The main-effects model is fitted to the factorial runs; centre runs measure curvature.
  std::vector<std::pair<Eigen::VectorXd, double>> factorial;
  for (const auto& r : runs) {
    if (r.status != "done" || !r.response) continue;
    const auto coded = coded_values(r);
    Eigen::VectorXd x(static_cast<Eigen::Index>(symbols.size()));
    for (std::size_t j = 0; j < symbols.size(); ++j) x(static_cast<Eigen::Index>(j)) = coded.at(symbols[j]);
    if (x.cwiseAbs().maxCoeff() == 0) {
      if (center_responses) center_responses->push_back(*r.response);
    } else {
      factorial.emplace_back(x, *r.response);
    }
  }
  doe::Dataset data{symbols, Eigen::MatrixXd(static_cast<Eigen::Index>(factorial.size()), static_cast<Eigen::Index>(symbols.size())),
                    Eigen::VectorXd(static_cast<Eigen::Index>(factorial.size())), "response"};
  for (std::size_t i = 0; i < factorial.size(); ++i) {
    data.x.row(static_cast<Eigen::Index>(i)) = factorial[i].first.transpose();
    data.y(static_cast<Eigen::Index>(i)) = factorial[i].second;
  }
  return data;
}

StageAnalysis analyze_screening(const CampaignSpec& spec, const std::vector<store::RunRecord>& runs) {
  std::vector<double> center;
  const doe::Dataset data = screening_dataset(spec, runs, &center);
  const std::vector<std::string>& symbols = data.factor_names;
  StageAnalysis out;
  try {
    const doe::Fit fit = doe::fit_least_squares(data, doe::model_terms("linear", symbols));
    const doe::Anova anova = doe::anova(data, fit);
    out.analysis = analysis_to_json(fit, anova);
    // Effects (high minus low = 2 x coded coefficient) ranked for the Pareto chart.
    struct Effect {
      std::string symbol, parameter;
      double effect, t, p;
    };
    std::vector<Effect> effects;
    for (const auto& c : fit.coefficients) {
      if (c.name == "intercept") continue;
      const auto it = std::find_if(spec.factors.begin(), spec.factors.end(), [&](const FactorSpec& f) { return f.symbol == c.name; });
      effects.push_back({c.name, it->parameter, 2 * c.estimate, c.t, c.p});
    }
    std::sort(effects.begin(), effects.end(), [](const Effect& a, const Effect& b) { return a.p < b.p; });
    json effect_list = json::array(), selected = json::array();
    int significant = 0;
    for (const auto& e : effects) {
      const bool sig = std::isfinite(e.p) && e.p < spec.pb.alpha;
      significant += sig;
      effect_list.push_back({{"symbol", e.symbol}, {"parameter", e.parameter}, {"effect", e.effect}, {"t", e.t},
                             {"p", std::isfinite(e.p) ? json(e.p) : json(nullptr)}, {"significant", sig}});
    }
    // Forward: the most significant factors, at most max_factors, at least 2 (a surface needs 2).
    const int forward = std::clamp(significant, 2, spec.pb.max_factors);
    for (int i = 0; i < forward && i < static_cast<int>(effects.size()); ++i) selected.push_back(effects[static_cast<std::size_t>(i)].symbol);
    out.analysis["effects"] = effect_list;
    out.analysis["selected"] = selected;
    out.analysis["significant_count"] = significant;
    if (significant < 2)
      out.analysis["note"] = "fewer than 2 factors significant at alpha = " + std::to_string(spec.pb.alpha) +
                             "; the 2 strongest go forward";
    if (!center.empty()) {
      double cm = 0;
      for (double c : center) cm += c / static_cast<double>(center.size());
      out.analysis["curvature"] = {{"center_mean", cm}, {"factorial_mean", data.y.mean()},
                                   {"difference", cm - data.y.mean()}};
    }
    std::string names;
    for (const auto& s : selected) names += (names.empty() ? "" : ", ") + s.get<std::string>();
    out.message = "screening: " + std::to_string(significant) + " significant factors; forward: " + names;
  } catch (const std::exception& e) {
    out.failed = true;
    out.message = std::string("screening analysis failed: ") + e.what();
    out.analysis = {{"error", out.message}};
  }
  return out;
}

}  // namespace soilcal::service
