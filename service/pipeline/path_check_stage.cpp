// Stage 2b: the steepest path's best step and its neighbours, re-run on fresh seeds. The path
// picks the best of several noisy runs, which is optimistically biased (the winner's curse;
// lanl/PyBNF PR #675 re-runs its top candidates for the same reason); the Box-Behnken design is
// centred on the step closest to the target on the fresh runs alone.
#include <algorithm>
#include <cmath>

#include "service/pipeline/stages.hpp"

namespace soilcal::service {
using nlohmann::json;

namespace {

// |mean - target| and its standard error
struct Distance {
  int step = 0;
  double deg = 0, se_deg = 0;
};

Distance distance_of(const PathStepResult& s, double target) {
  const double se = s.response.n > 1 ? s.response.sd / std::sqrt(static_cast<double>(s.response.n)) : 0.0;
  return {s.step, std::abs(s.response.mean - target), se};
}

}  // namespace

StagePlan plan_path_check(const CampaignSpec& spec, const PathDesign& path, const PathAnalysis& path_analysis) {
  const int last = static_cast<int>(path.points.size()) - 1;
  const int best = path_analysis.best_step;
  PathCheckDesign design;
  design.path_best_step = best;
  for (int step = std::max(0, best - 1); step <= std::min(last, best + 1); ++step) design.steps.push_back(step);
  const StageId id{StageKind::path_check};
  StagePlan plan{id, design, {}};
  for (int step : design.steps) {
    const PathPoint& p = path.points.at(static_cast<std::size_t>(step));
    FactorValues natural;
    for (const auto& f : spec.factors) natural[f.parameter] = p.natural.at(f.symbol);
    plan.points.push_back({json(p.coded).dump(), parameter_set(spec, natural).dump(),
                           replicate_seeds(spec.seed, seed_key(id), step, spec.sa.check_replicates)});
  }
  return plan;
}

Analysed<PathCheckAnalysis> analyse_path_check(const CampaignSpec& spec, const Runs& runs,
                                               const PathCheckDesign& design) {
  PathCheckAnalysis a;
  a.path_best_step = design.path_best_step;
  const double target = spec.target.mean_deg;
  std::vector<Distance> distances;
  for (const auto& s : summarize_points(runs)) {
    const int step = design.steps.at(static_cast<std::size_t>(s.index));
    SampleStats summary = s.response;
    summary.values.clear();
    const double rel = 100.0 * std::abs(summary.mean - target) / target;
    a.steps.push_back({step, summary, rel, 0.0, {}});
    distances.push_back(distance_of(a.steps.back(), target));
  }
  if (distances.empty()) return analysis_failed<PathCheckAnalysis>("path check: no finished run");
  std::sort(distances.begin(), distances.end(), [](const Distance& x, const Distance& y) { return x.deg < y.deg; });
  a.chosen_step = distances[0].step;
  a.determined = distances.size() == 1;
  if (distances.size() > 1) {
    a.runner_up = distances[1].step;
    a.margin_deg = distances[1].deg - distances[0].deg;
    a.margin_se_deg = std::hypot(distances[0].se_deg, distances[1].se_deg);
    a.determined = a.margin_deg > 2.0 * a.margin_se_deg;
  }
  std::string message = "path check: step " + std::to_string(a.chosen_step) + " closest to the target on fresh seeds";
  if (a.chosen_step != a.path_best_step)
    message += " (the path's best run was step " + std::to_string(a.path_best_step) + ")";
  if (!a.determined)
    message += "; undetermined against step " + std::to_string(*a.runner_up) + " (margin " +
               std::to_string(a.margin_deg) + " +- " + std::to_string(a.margin_se_deg) +
               " deg): centred on the closer, the Box-Behnken range spans both";
  return {std::move(a), false, message};
}

}  // namespace soilcal::service
