// Stage 2: steepest ascent/descent from the screening fit toward the target (paper Table 3).
#include <cmath>

#include "doe/steepest_path.hpp"
#include "service/json/doe_json.hpp"
#include "service/pipeline/stage_plan.hpp"

namespace soilcal::service {
using nlohmann::json;

StagePlan plan_path(const CampaignSpec& spec, const std::vector<store::RunRecord>& screening_runs,
                    const json& screening_analysis) {
  const doe::Dataset data = screening_dataset(spec, screening_runs);
  const doe::Fit fit = doe::fit_least_squares(data, doe::model_terms("linear", data.factor_names));
  const auto factors = doe_factors(spec);
  doe::SteepestPathOptions opt;
  opt.moving = screening_analysis.at("selected").get<std::vector<std::string>>();
  opt.steps = spec.sa.steps;
  opt.step_coded = spec.sa.step_coded;
  opt.rule = spec.sa.rule;
  if (opt.rule == doe::StepRule::sign_only) {
    // The paper's path: from the corner that moves the response away from the target, each
    // moving factor walks a fixed fraction of its range toward the other corner.
    const double direction = spec.target.mean_deg >= fit.predict(Eigen::VectorXd::Zero(data.x.cols())) ? 1.0 : -1.0;
    Eigen::VectorXd start = Eigen::VectorXd::Zero(data.x.cols());
    for (const auto& m : opt.moving) {
      const auto j = static_cast<Eigen::Index>(std::find(data.factor_names.begin(), data.factor_names.end(), m) - data.factor_names.begin());
      for (std::size_t c = 0; c < fit.terms.size(); ++c)
        if (fit.terms[c].order() == 1 && fit.terms[c].exponents[static_cast<std::size_t>(j)] == 1)
          start(j) = -direction * (fit.beta(static_cast<Eigen::Index>(c)) > 0 ? 1.0 : -1.0);
    }
    opt.start_coded = start;
  }
  const doe::SteepestPath path = doe::steepest_path(fit, factors, spec.target.mean_deg, opt);
  StagePlan plan{"sa", path_to_json(path, data.factor_names), {}};
  plan.design["moving"] = opt.moving;
  plan.design["target"] = spec.target.mean_deg;
  for (std::size_t i = 0; i < path.points.size(); ++i) {
    const auto& pt = path.points[i];
    json coded = json::object();
    std::map<std::string, double> natural;
    for (std::size_t j = 0; j < factors.size(); ++j) {
      coded[factors[j].name] = pt.coded(static_cast<Eigen::Index>(j));
      natural[spec.factors[j].parameter] = pt.natural(static_cast<Eigen::Index>(j));
    }
    store::NewPoint p{coded.dump(), parameter_set(spec, natural).dump(), {}};
    for (int r = 0; r < spec.sa.replicates; ++r)
      p.replicate_seeds.push_back(static_cast<std::int64_t>(run_seed(spec.seed, "sa", static_cast<int>(i), r)));
    plan.points.push_back(std::move(p));
  }
  return plan;
}

StageAnalysis analyze_path(const CampaignSpec& spec, const std::vector<store::RunRecord>& runs, const json& design) {
  StageAnalysis out;
  json steps = json::array();
  int best = -1;
  double best_error = 0;
  for (const auto& s : summarize_points(runs)) {
    const double rel = 100.0 * std::abs(s.mean - spec.target.mean_deg) / spec.target.mean_deg;
    steps.push_back({{"step", s.index}, {"mean", s.mean}, {"sd", s.sd}, {"n", s.n}, {"relative_error_percent", rel},
                     {"predicted", design["points"][static_cast<std::size_t>(s.index)]["predicted"]},
                     {"natural", design["points"][static_cast<std::size_t>(s.index)]["natural"]}});
    if (best < 0 || rel < best_error) {
      best = s.index;
      best_error = rel;
    }
  }
  if (best < 0) {
    out.failed = true;
    out.message = "steepest path: no finished run";
    out.analysis = {{"error", out.message}};
    return out;
  }
  out.analysis = {{"steps", steps}, {"best_step", best}, {"best_relative_error_percent", best_error},
                  {"target", spec.target.mean_deg}};
  out.message = "steepest path: best step " + std::to_string(best) + " (" + std::to_string(best_error) + "% from target)";
  return out;
}

}  // namespace soilcal::service
