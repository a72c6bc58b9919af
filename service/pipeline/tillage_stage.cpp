// The tillage stage (issue 18): the campaign's calibrated soil in the subsoiler bin
// (core/rigs/tillage_rig.hpp) at each requested depth and speed with replicate seeds. Runs on
// request, after the calibration; the analysis gives each condition's draft with its seed scatter,
// and the draft's linear trend in depth and speed with its uncertainty.
#include <cmath>

#include "doe/least_squares.hpp"
#include "doe/term.hpp"
#include "service/json/tillage_json.hpp"
#include "service/pipeline/stages.hpp"

namespace soilcal::service {
using nlohmann::json;

StagePlan plan_tillage(const CampaignSpec& spec, const TillageRequest& request, const ParameterSet& parameters,
                       int attempt) {
  const StageId id{StageKind::tillage, attempt};
  TillageDesign design{parameters,           *request.preset,    spec.rolling,
                       request.conditions(), request.replicates, request.tool.empty() ? "subsoiler" : "stl",
                       request.tool.size()};
  const json tool = request.tool.empty() ? json(nullptr) : triangles_to_json(request.tool);
  StagePlan plan{id, design, {}};
  for (std::size_t i = 0; i < design.conditions.size(); ++i) {
    const TillageCondition& c = design.conditions[i];
    const json test{{"rig", "tillage"},
                    {"preset", design.preset},
                    {"gamma_exponent", preset_gamma_exponent(design.preset)},
                    {"rolling", design.rolling},
                    {"depth_m", c.depth_m},
                    {"speed_m_s", c.speed_m_s},
                    {"tool", tool}};
    plan.points.push_back({json(c).dump(), parameters.dump(),
                           replicate_seeds(spec.seed, seed_key(id), static_cast<int>(i), request.replicates),
                           test.dump()});
  }
  return plan;
}

namespace {

// Least squares of the draft on the factors the request varied: its slope per factor with se,
// p and 95 % interval (doe::fit_least_squares, t with the residual df).
void fit_trends(const std::vector<TillageCondition>& at, const std::vector<double>& draft_N, TillageAnalysis& a) {
  std::vector<std::string> names;
  auto varied = [&](auto field) {
    for (const auto& c : at)
      if (c.*field != at.front().*field) return true;
    return false;
  };
  const bool depth = varied(&TillageCondition::depth_m), speed = varied(&TillageCondition::speed_m_s);
  if (depth) names.push_back("depth_m");
  if (speed) names.push_back("speed_m_s");
  if (names.empty() || static_cast<int>(at.size()) <= static_cast<int>(names.size()) + 1) return;
  doe::Dataset data{names, Eigen::MatrixXd(at.size(), names.size()), Eigen::VectorXd(at.size()), "draft_N"};
  for (std::size_t i = 0; i < at.size(); ++i) {
    int col = 0;
    if (depth) data.x(static_cast<Eigen::Index>(i), col++) = at[i].depth_m;
    if (speed) data.x(static_cast<Eigen::Index>(i), col++) = at[i].speed_m_s;
    data.y(static_cast<Eigen::Index>(i)) = draft_N[i];
  }
  const doe::Fit fit = doe::fit_least_squares(data, doe::model_terms("linear", names));
  a.residual_sd_N = std::sqrt(fit.sigma2);
  for (std::size_t k = 1; k < fit.coefficients.size(); ++k) {
    const doe::Coefficient& c = fit.coefficients[k];
    a.trends.push_back({c.name, c.estimate, c.std_error, c.p, c.ci95_low, c.ci95_high, c.p < 0.05});
  }
}

}  // namespace

Analysed<TillageAnalysis> analyse_tillage(const Runs& runs, const TillageDesign& design) {
  TillageAnalysis a;
  std::vector<std::vector<double>> draft(design.conditions.size()), vertical(draft.size()), lateral(draft.size()),
      density(draft.size());
  std::vector<TillageCondition> at;
  std::vector<double> all_draft;
  for (const auto& r : runs) {
    const auto i = static_cast<std::size_t>(r.point_index);
    if (i >= draft.size()) continue;
    if (!finished_ok(r) || !r.result_json) {
      ++a.runs_failed;
      continue;
    }
    const json result = json::parse(*r.result_json);
    draft[i].push_back(result.at("draft_N").at("mean").get<double>());
    vertical[i].push_back(result.at("vertical_N").at("mean").get<double>());
    lateral[i].push_back(result.at("lateral_N").at("mean").get<double>());
    density[i].push_back(result.at("bulk_density_kg_m3").get<double>());
    at.push_back(design.conditions[i]);
    all_draft.push_back(draft[i].back());
    ++a.runs_finished;
  }
  for (std::size_t i = 0; i < draft.size(); ++i) {
    TillageConditionResult c{design.conditions[i], sample_stats(draft[i]), sample_stats(vertical[i]),
                             sample_stats(lateral[i])};
    c.draft_se_N = c.draft_N.n > 1 ? c.draft_N.sd / std::sqrt(c.draft_N.n) : 0.0;
    c.bulk_density_kg_m3 = density[i].empty() ? 0.0 : sample_stats(density[i]).mean;
    c.failed = design.replicates - c.draft_N.n;
    a.conditions.push_back(std::move(c));
  }
  fit_trends(at, all_draft, a);
  // A tillage request never fails the campaign: its calibration stands whatever the rig does.
  std::string message = "tillage: " + std::to_string(a.runs_finished) + " runs finished";
  if (a.runs_failed) message += ", " + std::to_string(a.runs_failed) + " failed";
  for (const TillageTrend& t : a.trends)
    message += "; draft " + std::string(t.slope >= 0 ? "rises" : "falls") + " with " + t.factor +
               (t.significant ? "" : " (not significant, p = " + std::to_string(t.p) + ")");
  return {std::move(a), false, message};
}

}  // namespace soilcal::service
