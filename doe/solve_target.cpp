#include "doe/solve_target.hpp"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <nlopt.hpp>
#include <random>
#include <stdexcept>

namespace soilcal::doe {
namespace {

struct Problem {
  const Fit* fit;
  double target;
  Eigen::VectorXd anchor;  // the start being projected
  const SolveTargetOptions* options;
  std::vector<DesirabilityGoal> goals;  // factor goals then the response goal
};

double desirability_at(const Problem& pr, const Eigen::VectorXd& x) {
  std::vector<double> values(x.data(), x.data() + x.size());
  values.push_back(pr.fit->predict(x));
  return overall_desirability(pr.goals, values);
}

// Objective: squared distance to the anchor (projection onto the level surface); under the
// desirability preference, minus the desirability plus a small pull to the anchor for diversity.
double objective(unsigned n, const double* xp, double* grad, void* data) {
  const auto& pr = *static_cast<const Problem*>(data);
  const Eigen::Map<const Eigen::VectorXd> x(xp, n);
  const Eigen::VectorXd d = x - pr.anchor;
  double value = d.squaredNorm();
  if (grad) Eigen::Map<Eigen::VectorXd>(grad, n) = 2.0 * d;
  if (pr.options->preference == Preference::desirability) {
    const double pull = 1e-3;
    value *= pull;
    if (grad) Eigen::Map<Eigen::VectorXd>(grad, n) *= pull;
    Eigen::VectorXd xv = x;
    value -= desirability_at(pr, xv);
    if (grad) {  // central differences: desirability has kinks, the model is smooth
      for (unsigned j = 0; j < n; ++j) {
        const double h = 1e-6;
        Eigen::VectorXd a = xv, b = xv;
        a(j) += h;
        b(j) -= h;
        grad[j] -= (desirability_at(pr, a) - desirability_at(pr, b)) / (2 * h);
      }
    }
  }
  return value;
}

double on_target(unsigned n, const double* xp, double* grad, void* data) {
  const auto& pr = *static_cast<const Problem*>(data);
  const Eigen::Map<const Eigen::VectorXd> x(xp, n);
  if (grad) Eigen::Map<Eigen::VectorXd>(grad, n) = pr.fit->gradient(x);
  return pr.fit->predict(x) - pr.target;
}

double signed_prediction(unsigned n, const double* xp, double* grad, void* data) {
  const auto& [fit, sign] = *static_cast<const std::pair<const Fit*, double>*>(data);
  const Eigen::Map<const Eigen::VectorXd> x(xp, n);
  if (grad) Eigen::Map<Eigen::VectorXd>(grad, n) = sign * fit->gradient(x);
  return sign * fit->predict(x);
}

// Uniform double in [0, 1) from 53 random bits: the same on every platform for a given seed.
double unit_uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

std::vector<Eigen::VectorXd> start_points(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, int count,
                                          std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Eigen::VectorXd> starts{0.5 * (lo + hi)};
  while (static_cast<int>(starts.size()) < count) {
    Eigen::VectorXd s(lo.size());
    for (Eigen::Index j = 0; j < lo.size(); ++j) s(j) = lo(j) + unit_uniform(rng) * (hi(j) - lo(j));
    starts.push_back(s);
  }
  return starts;
}

// Runs an NLopt optimisation and returns the final point; NLopt's "roundoff limited" and
// "forced stop" still leave a usable x, which the caller checks against the constraint.
std::vector<double> run(nlopt::opt& opt, std::vector<double> x) {
  double value = 0;
  try {
    opt.optimize(x, value);
  } catch (const std::exception&) {
  }
  return x;
}

}  // namespace

TargetSolveResult solve_for_target(const Fit& fit, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                   double target, const SolveTargetOptions& options) {
  const auto k = static_cast<unsigned>(fit.factor_names.size());
  if (lower.size() != static_cast<Eigen::Index>(k) || upper.size() != static_cast<Eigen::Index>(k))
    throw std::invalid_argument("solve_for_target: bounds need " + std::to_string(k) + " values");
  if (!((upper - lower).array() > 0).all()) throw std::invalid_argument("solve_for_target: lower must be < upper");
  if (options.starts < 1 || options.starts > 10000)
    throw std::invalid_argument("solve_for_target: starts must be 1..10000");
  if (!options.factor_goals.empty() && options.factor_goals.size() != k)
    throw std::invalid_argument("solve_for_target: factor_goals needs one goal per factor");

  const std::vector<double> lo(lower.data(), lower.data() + k), hi(upper.data(), upper.data() + k);
  const auto starts = start_points(lower, upper, options.starts, options.seed);
  TargetSolveResult result;

  // The model's range over the box, from the same starts (bounded L-BFGS both ways).
  result.predicted_min = std::numeric_limits<double>::infinity();
  result.predicted_max = -result.predicted_min;
  for (const double sign : {1.0, -1.0}) {
    std::pair<const Fit*, double> data{&fit, sign};
    nlopt::opt opt(nlopt::LD_LBFGS, k);
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_min_objective(signed_prediction, &data);
    opt.set_xtol_rel(1e-10);
    opt.set_maxeval(500);
    for (const auto& s : starts) {
      const auto x = run(opt, std::vector<double>(s.data(), s.data() + k));
      const double y = fit.predict(Eigen::Map<const Eigen::VectorXd>(x.data(), k));
      result.predicted_min = std::min(result.predicted_min, y);
      result.predicted_max = std::max(result.predicted_max, y);
    }
  }
  result.reachable =
      target >= result.predicted_min - options.tolerance && target <= result.predicted_max + options.tolerance;

  Problem pr{
      &fit, target, {}, &options, options.factor_goals,
  };
  if (pr.goals.empty())
    for (unsigned j = 0; j < k; ++j) pr.goals.push_back({Goal::in_range, lo[j], hi[j]});
  DesirabilityGoal response = options.response_goal.value_or(
      DesirabilityGoal{Goal::target, result.predicted_min, result.predicted_max, target});
  pr.goals.push_back(response);

  const double t_crit = fit.df_residual > 0 ? gsl_cdf_tdist_Pinv(0.5 + 0.5 * options.confidence, fit.df_residual)
                                            : std::numeric_limits<double>::quiet_NaN();
  std::vector<TargetSolution> found;
  if (result.reachable) {
    for (const auto& s : starts) {
      pr.anchor = s;
      nlopt::opt opt(nlopt::LD_SLSQP, k);
      opt.set_lower_bounds(lo);
      opt.set_upper_bounds(hi);
      opt.set_min_objective(objective, &pr);
      opt.add_equality_constraint(on_target, &pr, 1e-10);
      opt.set_xtol_rel(1e-10);
      opt.set_maxeval(1000);
      const auto xv = run(opt, std::vector<double>(s.data(), s.data() + k));
      Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(xv.data(), k);
      x = x.cwiseMax(lower).cwiseMin(upper);
      const double y = fit.predict(x);
      if (std::abs(y - target) > options.tolerance * std::max(1.0, std::abs(target))) continue;
      const bool duplicate = std::any_of(found.begin(), found.end(), [&](const TargetSolution& f) {
        return (f.coded - x).cwiseAbs().maxCoeff() < options.min_separation_coded;
      });
      if (duplicate) continue;
      TargetSolution sol;
      sol.coded = x;
      sol.predicted = y;
      const double half = t_crit * std::sqrt(fit.sigma2 * (1.0 + fit.prediction_variance_factor(x)));
      sol.pi_low = y - half;
      sol.pi_high = y + half;
      sol.distance_to_center = (x - 0.5 * (lower + upper)).norm();
      sol.desirability = desirability_at(pr, x);
      found.push_back(sol);
    }
  }
  std::sort(found.begin(), found.end(), [&](const TargetSolution& a, const TargetSolution& b) {
    if (options.preference == Preference::desirability && a.desirability != b.desirability)
      return a.desirability > b.desirability;
    return a.distance_to_center < b.distance_to_center;
  });
  if (static_cast<int>(found.size()) > options.max_solutions)
    found.resize(static_cast<std::size_t>(options.max_solutions));
  result.solutions = std::move(found);
  return result;
}

}  // namespace soilcal::doe
