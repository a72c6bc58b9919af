// Stage 3: Box-Behnken design around the best step of the path, quadratic fit, ANOVA, residual
// diagnosis, and the solve for the target (Liu et al. 2023, Tables 4-5, Eqs. 8-10).
#include <algorithm>
#include <cmath>

#include "doe/anova.hpp"
#include "doe/designs/box_behnken.hpp"
#include "doe/designs/central_composite.hpp"
#include "doe/prediction_precision.hpp"
#include "doe/solve_target.hpp"
#include "doe/term_diagnosis.hpp"
#include "service/json/doe_json.hpp"
#include "service/pipeline/stages.hpp"

namespace soilcal::service {
using nlohmann::json;

namespace {

const FactorSpec& factor_by_symbol(const CampaignSpec& spec, const std::string& symbol) {
  return *std::find_if(spec.factors.begin(), spec.factors.end(),
                       [&](const FactorSpec& f) { return f.symbol == symbol; });
}

// Levels: the best step in the middle, its neighbours on the path as -1 and +1 (the paper's
// Table 4), kept inside the screening range.
std::vector<doe::Factor> surface_levels(const CampaignSpec& spec, const PathDesign& path, int best) {
  const int last = static_cast<int>(path.points.size()) - 1;
  const int other = best < last ? best + 1 : best - 1;
  std::vector<doe::Factor> levels;
  for (const auto& m : path.moving) {
    const FactorSpec& f = factor_by_symbol(spec, m);
    const double center = path.points.at(static_cast<std::size_t>(best)).natural.at(m);
    double half = std::abs(path.points.at(static_cast<std::size_t>(other)).natural.at(m) - center);
    if (!(half > 0)) half = 0.25 * (f.high - f.low);
    levels.push_back({m, std::max(f.low, center - half), std::min(f.high, center + half), "", false});
  }
  return levels;
}

// Factors that did not go forward stay at the middle of their screening range (the paper).
FactorValues held_factors(const CampaignSpec& spec, const std::vector<std::string>& moving) {
  FactorValues held;
  for (const auto& f : spec.factors)
    if (std::find(moving.begin(), moving.end(), f.symbol) == moving.end())
      held[f.parameter] = doe::Factor{f.symbol, f.low, f.high, "", f.log_scale}.to_natural(0.0);
  return held;
}

// The finished runs as the surface's observations (one replicate each), by factor symbol.
std::vector<SurfaceObservation> surface_observations(const Runs& runs, const std::vector<std::string>& symbols) {
  std::vector<SurfaceObservation> out;
  for (const auto& r : runs) {
    if (!finished_ok(r)) continue;
    const auto coded = coded_values(r);
    SurfaceObservation o{{}, *r.response, 1};
    for (const auto& s : symbols) o.coded[s] = coded.at(s);
    out.push_back(std::move(o));
  }
  return out;
}

// Observations as a dataset: a verification mean enters as its replicates (the same
// least-squares coefficients as its runs; the residual df then count them as runs).
doe::Dataset dataset_of(const std::vector<SurfaceObservation>& obs, const std::vector<std::string>& symbols) {
  Eigen::Index n = 0;
  for (const auto& o : obs) n += std::max(1, o.replicates);
  doe::Dataset data{symbols, Eigen::MatrixXd(n, static_cast<Eigen::Index>(symbols.size())), Eigen::VectorXd(n),
                    "aor_deg"};
  Eigen::Index i = 0;
  for (const auto& o : obs)
    for (int r = 0; r < std::max(1, o.replicates); ++r, ++i) {
      for (std::size_t j = 0; j < symbols.size(); ++j) data.x(i, static_cast<Eigen::Index>(j)) = o.coded.at(symbols[j]);
      data.y(i) = o.response;
    }
  return data;
}

// The regression tables for the page: ANOVA, term diagnosis, predicted against actual, and the
// polynomial's coefficients (the page evaluates it for the contour plot).
json regression_tables(const doe::Dataset& data, const std::vector<doe::Term>& terms, const doe::Fit& fit,
                       const doe::Anova& anova) {
  json tables = analysis_to_json(fit, anova);
  tables["diagnosis"] = diagnosis_to_json(doe::diagnose_terms(data, terms));
  json observed = json::array();
  for (Eigen::Index i = 0; i < data.y.size(); ++i)
    observed.push_back({{"actual", data.y(i)}, {"predicted", fit.fitted(i)}});
  tables["predicted_vs_actual"] = observed;
  json model = json::array();
  for (std::size_t c = 0; c < fit.terms.size(); ++c)
    model.push_back({{"exponents", fit.terms[c].exponents}, {"coef", fit.beta(static_cast<Eigen::Index>(c))}});
  tables["polynomial"] = model;
  return tables;
}

TargetSolution solution_of(const CampaignSpec& spec, const SurfaceDesign& design, const doe::Fit& fit,
                           const doe::TargetSolution& s) {
  TargetSolution out;
  FactorValues natural = design.held;
  for (std::size_t j = 0; j < design.factors.size(); ++j) {
    const FactorRange& f = design.factors[j];
    const double c = s.coded(static_cast<Eigen::Index>(j));
    out.coded[f.symbol] = c;
    const std::string& param = design.parameters.at(f.symbol);
    natural[param] = doe::Factor{f.symbol, f.low, f.high, "", false}.to_natural(c);
    out.values[param] = natural[param];
  }
  out.predicted = s.predicted;
  out.pi_low = s.pi_low;
  out.pi_high = s.pi_high;
  out.distance_to_center = s.distance_to_center;
  if (std::isfinite(fit.sigma2))
    out.prediction_se_deg = std::sqrt(fit.sigma2 * fit.prediction_variance_factor(s.coded));
  out.parameters = parameter_set(spec, natural);
  return out;
}

// Replicates of every run so that the quadratic's mean prediction at the design's least
// precise run has a standard error of at most plan.bb.prediction_se_deg at the seed noise seen so
// far; plan.max_runs caps them.
SurfaceSizing size_surface(const CampaignSpec& spec, const doe::Design& d, const SeedNoise& noise) {
  SurfaceSizing z;
  z.noise = noise;
  z.wanted_se_deg = spec.bb.prediction_se_deg;
  z.variance_factor = doe::max_prediction_variance_factor(d.coded, doe::model_terms("quadratic", d.factor_names));
  const int max_replicates = std::max(1, spec.max_runs / d.runs());
  const int wanted =
      doe::replicates_for_prediction_se(z.variance_factor, noise.sd_deg, z.wanted_se_deg, max_replicates + 1);
  z.replicates = std::clamp(std::max(wanted, spec.bb.replicates), 1, max_replicates);
  z.capped = wanted > max_replicates;
  z.se_deg = noise.sd_deg * std::sqrt(z.variance_factor / z.replicates);
  return z;
}

}  // namespace

StagePlan plan_surface(const CampaignSpec& spec, const PathDesign& path, int centre_step,
                       const std::optional<SeedNoise>& noise, int attempt) {
  const std::vector<std::string>& moving = path.moving;
  const std::vector<doe::Factor> levels = surface_levels(spec, path, centre_step);
  const doe::Design d = moving.size() >= 3
                            ? doe::box_behnken(moving, spec.bb.center_points)
                            : doe::central_composite(moving, doe::CcdAlpha::face_centered, spec.bb.center_points);
  SurfaceDesign design;
  design.replicates = spec.bb.replicates;
  if (noise && spec.bb.prediction_se_deg > 0) {
    design.sizing = size_surface(spec, d, *noise);
    design.replicates = design.sizing->replicates;
  }
  design.layout = design_to_json(d, levels);
  for (const auto& l : levels) design.factors.push_back({l.name, l.low, l.high});
  for (const auto& m : moving) design.parameters[m] = factor_by_symbol(spec, m).parameter;
  design.path_best_step = centre_step;
  design.held = held_factors(spec, moving);
  const StageId id{StageKind::surface, attempt};
  StagePlan plan{id, design, {}};
  for (int i = 0; i < d.runs(); ++i) {
    json coded = json::object();
    FactorValues natural = design.held;
    for (std::size_t j = 0; j < moving.size(); ++j) {
      const double c = d.coded(i, static_cast<Eigen::Index>(j));
      coded[moving[j]] = c;
      natural[design.parameters.at(moving[j])] = levels[j].to_natural(c);
    }
    plan.points.push_back({coded.dump(), parameter_set(spec, natural).dump(),
                           replicate_seeds(spec.seed, seed_key(id), i, design.replicates)});
  }
  return plan;
}

namespace {

std::vector<std::string> symbols_of(const SurfaceDesign& design) {
  std::vector<std::string> symbols;
  for (const auto& f : design.factors) symbols.push_back(f.symbol);
  return symbols;
}

doe::TargetSolveResult solve(const CampaignSpec& spec, const doe::Fit& fit, std::size_t factors) {
  doe::SolveTargetOptions opt;
  opt.starts = spec.solve.starts;
  opt.seed = spec.seed;
  opt.preference = spec.solve.preference;
  const Eigen::VectorXd lo = -Eigen::VectorXd::Ones(static_cast<Eigen::Index>(factors));
  return doe::solve_for_target(fit, lo, -lo, spec.target.mean_deg, opt);
}

// The stage's line for the event log: the fit, its solutions, the first one's precision, and a
// lack of fit the replicated test can see.
std::string surface_message(const doe::Anova& anova, const SurfaceAnalysis& a) {
  std::string message = "response surface: R^2 " + std::to_string(anova.r2) + ", " +
                        std::to_string(a.solutions.size()) + " solutions on the target surface";
  if (const auto se = a.solutions.front().prediction_se_deg) {
    char line[96];
    std::snprintf(line, sizeof line, "; the first predicted to +- %.2f deg (SE of the fit's mean)", *se);
    message += line;
  }
  // replicated, the test has the power to see a response the quadratic does not follow; the
  // verification then decides, and a miss refits the surface with its runs
  if (anova.lack_of_fit && anova.lack_of_fit->lack_of_fit.p && *anova.lack_of_fit->lack_of_fit.p < 0.05) {
    char line[160];
    std::snprintf(line, sizeof line,
                  "; lack of fit p %.3g: the quadratic misses the response between its runs, so the "
                  "solutions rest on the verification",
                  *anova.lack_of_fit->lack_of_fit.p);
    message += line;
  }
  return message;
}

}  // namespace

Analysed<SurfaceAnalysis> analyse_surface(const CampaignSpec& spec, const Runs& runs, const SurfaceDesign& design) {
  const std::vector<std::string> symbols = symbols_of(design);
  std::vector<SurfaceObservation> observations = surface_observations(runs, symbols);
  const doe::Dataset data = dataset_of(observations, symbols);
  try {
    const auto terms = doe::model_terms("quadratic", symbols);
    const doe::Fit fit = doe::fit_least_squares(data, terms);
    const doe::Anova anova = doe::anova(data, fit);
    SurfaceAnalysis a;
    a.regression = regression_tables(data, terms, fit, anova);
    a.r2 = anova.r2;
    a.observations = std::move(observations);
    if (anova.lack_of_fit && anova.lack_of_fit->pure_error.df > 0)
      a.pure_error = SeedNoise{std::sqrt(anova.lack_of_fit->pure_error.ms),
                               anova.lack_of_fit->pure_error.df,
                               {stage_name(StageKind::surface)}};
    const doe::TargetSolveResult solved = solve(spec, fit, symbols.size());
    a.target_reachable = solved.reachable;
    a.predicted_range = {solved.predicted_min, solved.predicted_max};
    for (const auto& s : solved.solutions) a.solutions.push_back(solution_of(spec, design, fit, s));
    if (!solved.reachable || a.solutions.empty()) {
      const std::string message = "response surface: the target " + std::to_string(spec.target.mean_deg) +
                                  " is outside the fitted range [" + std::to_string(solved.predicted_min) + ", " +
                                  std::to_string(solved.predicted_max) + "] of the design region";
      return {std::move(a), true, message};
    }
    std::string message = surface_message(anova, a);  // before `a` is moved
    return {std::move(a), false, std::move(message)};
  } catch (const std::exception& e) {
    return analysis_failed<SurfaceAnalysis>(std::string("response surface analysis failed: ") + e.what());
  }
}

std::optional<StagePlan> plan_more_surface_replicates(const CampaignSpec& spec, const PathDesign& path,
                                                      const SurfaceDesign& design, const SurfaceAnalysis& surface,
                                                      int attempt) {
  if (!design.sizing || !surface.pure_error || attempt > 2) return std::nullopt;
  const double se = surface.pure_error->sd_deg * std::sqrt(design.sizing->variance_factor / design.replicates);
  if (se <= spec.bb.prediction_se_deg) return std::nullopt;
  StagePlan more = plan_surface(spec, path, design.path_best_step, surface.pure_error, attempt);
  if (more.design.get<SurfaceDesign>().replicates <= design.replicates) return std::nullopt;
  return more;
}

std::optional<TargetSolution> refitted_solution(const CampaignSpec& spec, const SurfaceDesign& design,
                                                const SurfaceAnalysis& surface,
                                                const std::vector<SurfaceObservation>& verified) {
  if (surface.observations.empty()) return std::nullopt;
  const std::vector<std::string> symbols = symbols_of(design);
  std::vector<SurfaceObservation> all = surface.observations;
  all.insert(all.end(), verified.begin(), verified.end());
  try {
    const doe::Dataset data = dataset_of(all, symbols);
    const doe::Fit fit = doe::fit_least_squares(data, doe::model_terms("quadratic", symbols));
    const doe::TargetSolveResult solved = solve(spec, fit, symbols.size());
    const double separation = doe::SolveTargetOptions{}.min_separation_coded;
    for (const auto& s : solved.solutions) {
      const bool tried = std::any_of(verified.begin(), verified.end(), [&](const SurfaceObservation& v) {
        double d = 0.0;
        for (std::size_t j = 0; j < symbols.size(); ++j)
          d = std::max(d, std::abs(s.coded(static_cast<Eigen::Index>(j)) - v.coded.at(symbols[j])));
        return d < separation;
      });
      if (!tried) return solution_of(spec, design, fit, s);
    }
  } catch (const std::exception&) {  // a refit that cannot be solved leaves the surface's own ranking
  }
  return std::nullopt;
}

}  // namespace soilcal::service
