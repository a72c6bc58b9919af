// Stage 2: steepest ascent/descent from the screening fit toward the target (Liu et al. 2023,
// Table 3).
#include <cmath>

#include "doe/steepest_path.hpp"
#include "service/pipeline/screening_dataset.hpp"

namespace soilcal::service {
using nlohmann::json;

namespace {

FactorValues by_name(const Eigen::VectorXd& x, const std::vector<std::string>& names) {
  FactorValues v;
  for (std::size_t i = 0; i < names.size(); ++i) v[names[i]] = x(static_cast<Eigen::Index>(i));
  return v;
}

// The paper's path: from the corner that moves the response away from the target, each moving
// factor walks a fixed fraction of its range toward the other corner.
Eigen::VectorXd sign_rule_start(const CampaignSpec& spec, const doe::Fit& fit, const doe::Dataset& data,
                                const std::vector<std::string>& moving) {
  const double direction = spec.target.mean_deg >= fit.predict(Eigen::VectorXd::Zero(data.x.cols())) ? 1.0 : -1.0;
  Eigen::VectorXd start = Eigen::VectorXd::Zero(data.x.cols());
  for (const auto& m : moving) {
    const auto j = static_cast<Eigen::Index>(std::find(data.factor_names.begin(), data.factor_names.end(), m) -
                                             data.factor_names.begin());
    for (std::size_t c = 0; c < fit.terms.size(); ++c)
      if (fit.terms[c].order() == 1 && fit.terms[c].exponents[static_cast<std::size_t>(j)] == 1)
        start(j) = -direction * (fit.beta(static_cast<Eigen::Index>(c)) > 0 ? 1.0 : -1.0);
  }
  return start;
}

PathDesign path_design(const doe::SteepestPath& path, const std::vector<std::string>& names,
                       const std::vector<std::string>& moving, double target) {
  PathDesign d;
  d.direction = path.direction > 0 ? "ascent" : "descent";
  d.gradient_coded = by_name(path.gradient_coded, names);
  d.target_step = path.target_step;
  for (const auto& p : path.points)
    d.points.push_back({p.step, by_name(p.coded, names), by_name(p.natural, names), p.predicted, p.clipped});
  d.moving = moving;
  d.target = target;
  return d;
}

}  // namespace

StagePlan plan_path(const CampaignSpec& spec, const Runs& screening_runs, const ScreeningAnalysis& screening) {
  const doe::Dataset data = screening_dataset(spec, screening_runs);
  const doe::Fit fit = doe::fit_least_squares(data, doe::model_terms("linear", data.factor_names));
  const auto factors = doe_factors(spec);
  doe::SteepestPathOptions opt;
  opt.moving = screening.selected;
  opt.steps = spec.sa.steps;
  opt.step_coded = spec.sa.step_coded;
  opt.rule = spec.sa.rule;
  if (opt.rule == doe::StepRule::sign_only) opt.start_coded = sign_rule_start(spec, fit, data, opt.moving);
  const doe::SteepestPath path = doe::steepest_path(fit, factors, spec.target.mean_deg, opt);
  const StageId id{StageKind::path};
  StagePlan plan{id, path_design(path, data.factor_names, opt.moving, spec.target.mean_deg), {}};
  for (std::size_t i = 0; i < path.points.size(); ++i) {
    const auto& pt = path.points[i];
    json coded = json::object();
    std::map<std::string, double> natural;
    for (std::size_t j = 0; j < factors.size(); ++j) {
      coded[factors[j].name] = pt.coded(static_cast<Eigen::Index>(j));
      natural[spec.factors[j].parameter] = pt.natural(static_cast<Eigen::Index>(j));
    }
    plan.points.push_back({coded.dump(), parameter_set(spec, natural).dump(),
                           replicate_seeds(spec.seed, seed_key(id), static_cast<int>(i), spec.sa.replicates)});
  }
  return plan;
}

Analysed<PathAnalysis> analyse_path(const CampaignSpec& spec, const Runs& runs, const PathDesign& design) {
  PathAnalysis a;
  a.target = spec.target.mean_deg;
  int best = -1;
  for (const auto& s : summarize_points(runs)) {
    const double rel = 100.0 * std::abs(s.response.mean - spec.target.mean_deg) / spec.target.mean_deg;
    const PathPoint& p = design.points.at(static_cast<std::size_t>(s.index));
    SampleStats summary = s.response;
    summary.values.clear();  // the steps table shows mean, sd, n
    a.steps.push_back({s.index, summary, rel, p.predicted, p.natural});
    if (best < 0 || rel < a.best_relative_error_percent) {
      best = s.index;
      a.best_relative_error_percent = rel;
    }
  }
  if (best < 0) return analysis_failed<PathAnalysis>("steepest path: no finished run");
  a.best_step = best;
  const std::string message = "steepest path: best step " + std::to_string(best) + " (" +
                              std::to_string(a.best_relative_error_percent) + "% from target)";
  return {std::move(a), false, message};
}

}  // namespace soilcal::service
