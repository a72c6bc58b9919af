#include "doe/steepest_path.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace soilcal::doe {

SteepestPath steepest_path(const Fit& fit, const std::vector<Factor>& factors, double target,
                           const SteepestPathOptions& opt) {
  const int k = static_cast<int>(fit.factor_names.size());
  if (static_cast<int>(factors.size()) != k)
    throw std::invalid_argument("steepest_path: " + std::to_string(factors.size()) + " factors for a fit over " +
                                std::to_string(k));
  if (opt.steps < 2 || opt.steps > 100) throw std::invalid_argument("steepest_path: steps must be 2..100");
  if (!(opt.step_coded > 0) || opt.step_coded > 10)
    throw std::invalid_argument("steepest_path: step_coded must be in (0, 10]");

  // Main-effect coefficients in coded units.
  SteepestPath path;
  path.gradient_coded = Eigen::VectorXd::Zero(k);
  std::vector<bool> moves(static_cast<std::size_t>(k), opt.moving.empty());
  for (const std::string& name : opt.moving) {
    const auto it = std::find(fit.factor_names.begin(), fit.factor_names.end(), name);
    if (it == fit.factor_names.end())
      throw std::invalid_argument("steepest_path: unknown moving factor '" + name + "'");
    moves[static_cast<std::size_t>(it - fit.factor_names.begin())] = true;
  }
  for (int j = 0; j < k; ++j) {
    if (!moves[static_cast<std::size_t>(j)]) continue;
    bool found = false;
    for (std::size_t c = 0; c < fit.terms.size(); ++c) {
      const Term& t = fit.terms[c];
      if (t.order() == 1 && t.exponents[static_cast<std::size_t>(j)] == 1) {
        path.gradient_coded(j) = fit.beta(static_cast<Eigen::Index>(c));
        found = true;
      }
    }
    if (!found && !opt.moving.empty())
      throw std::invalid_argument("steepest_path: the fit has no main effect for '" +
                                  fit.factor_names[static_cast<std::size_t>(j)] + "'");
  }
  const double bmax = path.gradient_coded.cwiseAbs().maxCoeff();
  if (!(bmax > 0)) throw std::invalid_argument("steepest_path: all moving main effects are zero");

  Eigen::VectorXd lo(k), hi(k);
  for (int j = 0; j < k; ++j) {
    factors[static_cast<std::size_t>(j)].validate();
    if (opt.allowed_natural.empty()) {
      lo(j) = -1.0;
      hi(j) = 1.0;
    } else {
      const auto [a, b] = opt.allowed_natural.at(static_cast<std::size_t>(j));
      lo(j) =
          std::min(factors[static_cast<std::size_t>(j)].to_coded(a), factors[static_cast<std::size_t>(j)].to_coded(b));
      hi(j) =
          std::max(factors[static_cast<std::size_t>(j)].to_coded(a), factors[static_cast<std::size_t>(j)].to_coded(b));
    }
  }
  const Eigen::VectorXd start = opt.start_coded.value_or(Eigen::VectorXd::Zero(k));
  if (start.size() != k) throw std::invalid_argument("steepest_path: start has the wrong number of factors");

  path.direction = target >= fit.predict(start) ? +1 : -1;
  Eigen::VectorXd delta(k);
  for (int j = 0; j < k; ++j) {
    const double b = path.gradient_coded(j);
    delta(j) = opt.rule == StepRule::proportional ? opt.step_coded * b / bmax
                                                  : (b > 0   ? 1.0
                                                     : b < 0 ? -1.0
                                                             : 0.0) *
                                                        opt.step_coded;
  }
  delta *= path.direction;

  for (int s = 0; s < opt.steps; ++s) {
    PathPoint p;
    p.step = s;
    p.coded = start + s * delta;
    for (int j = 0; j < k; ++j) {
      const double c = std::clamp(p.coded(j), lo(j), hi(j));
      p.clipped = p.clipped || std::abs(c - p.coded(j)) > 1e-12;
      p.coded(j) = c;
    }
    p.natural.resize(k);
    for (int j = 0; j < k; ++j) p.natural(j) = factors[static_cast<std::size_t>(j)].to_natural(p.coded(j));
    p.predicted = fit.predict(p.coded);
    if (!path.target_step && path.direction * (p.predicted - target) >= 0) path.target_step = s;
    path.points.push_back(p);
  }
  return path;
}

}  // namespace soilcal::doe
