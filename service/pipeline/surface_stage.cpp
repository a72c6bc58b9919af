// Stage 3: Box-Behnken design around the best step of the path, quadratic fit, ANOVA, residual
// diagnosis, and the solve for the target (paper Tables 4-5, Eq. 8-10).
#include <algorithm>
#include <cmath>

#include "doe/anova.hpp"
#include "doe/designs/box_behnken.hpp"
#include "doe/designs/central_composite.hpp"
#include "doe/solve_target.hpp"
#include "doe/term_diagnosis.hpp"
#include "service/json/doe_json.hpp"
#include "service/pipeline/stage_plan.hpp"

namespace soilcal::service {
using nlohmann::json;

namespace {

const FactorSpec& factor_by_symbol(const CampaignSpec& spec, const std::string& symbol) {
  return *std::find_if(spec.factors.begin(), spec.factors.end(), [&](const FactorSpec& f) { return f.symbol == symbol; });
}

}  // namespace

StagePlan plan_surface(const CampaignSpec& spec, const json& path_design, const json& path_analysis,
                       const json& /*screening_analysis*/) {
  const auto moving = path_design.at("moving").get<std::vector<std::string>>();
  const auto& points = path_design.at("points");
  const int best = path_analysis.at("best_step").get<int>();
  const int last = static_cast<int>(points.size()) - 1;
  // Levels: the best step in the middle, its neighbours on the path as -1 and +1 (the paper's
  // Table 4), kept inside the screening range.
  std::vector<doe::Factor> levels;
  for (const auto& m : moving) {
    const FactorSpec& f = factor_by_symbol(spec, m);
    const double center = points[static_cast<std::size_t>(best)]["natural"][m].get<double>();
    const int other = best < last ? best + 1 : best - 1;
    double half = std::abs(points[static_cast<std::size_t>(other)]["natural"][m].get<double>() - center);
    if (!(half > 0)) half = 0.25 * (f.high - f.low);
    const double lo = std::max(f.low, center - half), hi = std::min(f.high, center + half);
    levels.push_back({m, lo, hi, "", false});
  }
  const doe::Design d = moving.size() >= 3 ? doe::box_behnken(moving, spec.bb.center_points)
                                           : doe::central_composite(moving, doe::CcdAlpha::face_centered, spec.bb.center_points);
  StagePlan plan{"bb", design_to_json(d, levels), {}};
  json parameters = json::object();
  for (const auto& m : moving) parameters[m] = factor_by_symbol(spec, m).parameter;
  plan.design["parameters"] = parameters;
  plan.design["path_best_step"] = best;
  // Factors that did not go forward stay at the middle of their screening range (the paper).
  std::map<std::string, double> held;
  for (const auto& f : spec.factors)
    if (std::find(moving.begin(), moving.end(), f.symbol) == moving.end())
      held[f.parameter] = doe::Factor{f.symbol, f.low, f.high, "", f.log_scale}.to_natural(0.0);
  plan.design["held"] = held;
  for (int i = 0; i < d.runs(); ++i) {
    json coded = json::object();
    std::map<std::string, double> natural = held;
    for (std::size_t j = 0; j < moving.size(); ++j) {
      const double c = d.coded(i, static_cast<Eigen::Index>(j));
      coded[moving[j]] = c;
      natural[factor_by_symbol(spec, moving[j]).parameter] = levels[j].to_natural(c);
    }
    store::NewPoint p{coded.dump(), parameter_set(spec, natural).dump(), {}};
    for (int r = 0; r < spec.bb.replicates; ++r)
      p.replicate_seeds.push_back(static_cast<std::int64_t>(run_seed(spec.seed, "bb", i, r)));
    plan.points.push_back(std::move(p));
  }
  return plan;
}

StageAnalysis analyze_surface(const CampaignSpec& spec, const std::vector<store::RunRecord>& runs, const json& design) {
  StageAnalysis out;
  std::vector<std::string> symbols;
  std::vector<doe::Factor> levels;
  for (const auto& f : design.at("factors")) {
    symbols.push_back(f["name"]);
    levels.push_back({f["name"], f["low"], f["high"], "", false});
  }
  std::vector<const store::RunRecord*> done;
  for (const auto& r : runs)
    if (r.status == "done" && r.response) done.push_back(&r);
  doe::Dataset data{symbols, Eigen::MatrixXd(static_cast<Eigen::Index>(done.size()), static_cast<Eigen::Index>(symbols.size())),
                    Eigen::VectorXd(static_cast<Eigen::Index>(done.size())), "aor_deg"};
  for (std::size_t i = 0; i < done.size(); ++i) {
    const auto coded = coded_values(*done[i]);
    for (std::size_t j = 0; j < symbols.size(); ++j) data.x(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = coded.at(symbols[j]);
    data.y(static_cast<Eigen::Index>(i)) = *done[i]->response;
  }
  try {
    const auto terms = doe::model_terms("quadratic", symbols);
    const doe::Fit fit = doe::fit_least_squares(data, terms);
    const doe::Anova anova = doe::anova(data, fit);
    out.analysis = analysis_to_json(fit, anova);
    out.analysis["diagnosis"] = diagnosis_to_json(doe::diagnose_terms(data, terms));
    json observed = json::array();
    for (Eigen::Index i = 0; i < data.y.size(); ++i)
      observed.push_back({{"actual", data.y(i)}, {"predicted", fit.fitted(i)}});
    out.analysis["predicted_vs_actual"] = observed;

    doe::SolveTargetOptions opt;
    opt.starts = spec.solve.starts;
    opt.seed = spec.seed;
    opt.preference = spec.solve.preference;
    const Eigen::VectorXd lo = -Eigen::VectorXd::Ones(static_cast<Eigen::Index>(symbols.size()));
    const doe::TargetSolveResult solved = doe::solve_for_target(fit, lo, -lo, spec.target.mean_deg, opt);
    out.analysis["target_reachable"] = solved.reachable;
    out.analysis["predicted_range"] = {solved.predicted_min, solved.predicted_max};
    // Coefficients for the contour plot: the page evaluates the fitted polynomial itself.
    json model = json::array();
    for (std::size_t c = 0; c < fit.terms.size(); ++c)
      model.push_back({{"exponents", fit.terms[c].exponents}, {"coef", fit.beta(static_cast<Eigen::Index>(c))}});
    out.analysis["polynomial"] = model;
    json solutions = json::array();
    const auto held = design.at("held").get<std::map<std::string, double>>();
    for (const auto& s : solved.solutions) {
      std::map<std::string, double> natural = held;
      json coded = json::object(), named = json::object();
      for (std::size_t j = 0; j < symbols.size(); ++j) {
        const double c = s.coded(static_cast<Eigen::Index>(j));
        coded[symbols[j]] = c;
        const std::string param = design["parameters"][symbols[j]];
        natural[param] = levels[j].to_natural(c);
        named[param] = natural[param];
      }
      solutions.push_back({{"coded", coded}, {"values", named}, {"predicted", s.predicted}, {"pi_low", s.pi_low},
                           {"pi_high", s.pi_high}, {"distance_to_center", s.distance_to_center},
                           {"parameters", parameter_set(spec, natural)}});
    }
    out.analysis["solutions"] = solutions;
    if (!solved.reachable || solutions.empty()) {
      out.failed = true;
      out.message = "response surface: the target " + std::to_string(spec.target.mean_deg) +
                    " is outside the fitted range [" + std::to_string(solved.predicted_min) + ", " +
                    std::to_string(solved.predicted_max) + "] of the design region";
    } else {
      out.message = "response surface: R^2 " + std::to_string(anova.r2) + ", " + std::to_string(solutions.size()) +
                    " solutions on the target surface";
    }
  } catch (const std::exception& e) {
    out.failed = true;
    out.message = std::string("response surface analysis failed: ") + e.what();
    out.analysis = {{"error", out.message}};
  }
  return out;
}

}  // namespace soilcal::service
