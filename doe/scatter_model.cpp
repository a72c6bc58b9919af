#include "doe/scatter_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "doe/minimise_1d.hpp"

namespace soilcal::doe {
namespace {

/// The model as shape times scale: var_j = sigma^2 g_j(theta), g_j = (1 - theta) + theta (m_j / m)^2
/// with m the levels' root-mean-square mean, theta in [0, 1] (0: constant, 1: proportional). The
/// scale's maximum likelihood is closed-form given the shape, sigma^2 = sum d_j s_j^2 / g_j / sum d_j,
/// so the likelihood is profiled over theta alone.
struct Levels {
  std::vector<double> d, s2, m2;  ///< df, sample variance, (mean / rms mean)^2
  double df = 0;
};

double shape(const Levels& l, std::size_t j, double theta) { return std::max((1.0 - theta) + theta * l.m2[j], 1e-12); }

double scale(const Levels& l, double theta) {
  double ss = 0;
  for (std::size_t j = 0; j < l.d.size(); ++j) ss += l.d[j] * l.s2[j] / shape(l, j, theta);
  return ss / l.df;
}

/// -2 log likelihood less its constant: sum d_j (log sigma^2 g_j + s_j^2 / (sigma^2 g_j)), where
/// the last term sums to sum d_j at the profiled sigma^2.
double deviance(const Levels& l, double theta) {
  double dev = l.df * std::log(scale(l, theta));
  for (std::size_t j = 0; j < l.d.size(); ++j) dev += l.d[j] * std::log(shape(l, j, theta));
  return dev;
}

}  // namespace

double ScatterModel::sd_at(double mean) const { return std::sqrt(sd0 * sd0 + cv * cv * mean * mean); }

ScatterModel fit_scatter(const std::vector<SampleSummary>& levels) {
  Levels l;
  std::vector<double> means;
  for (const SampleSummary& s : levels) {
    if (!std::isfinite(s.mean) || !std::isfinite(s.sd))
      throw std::invalid_argument("fit_scatter: a level's mean or sd is not finite");
    if (s.n < 2) continue;
    l.d.push_back(s.n - 1.0);
    l.s2.push_back(s.sd * s.sd);
    means.push_back(s.mean);
    l.df += s.n - 1.0;
  }
  if (l.d.empty()) throw std::invalid_argument("fit_scatter: needs a level with n >= 2");
  double rms = 0;
  for (std::size_t j = 0; j < means.size(); ++j) rms += l.d[j] * means[j] * means[j];
  rms = std::sqrt(rms / l.df);
  for (double m : means) l.m2.push_back(rms > 0 ? (m / rms) * (m / rms) : 1.0);

  ScatterModel out;
  const bool one_level = l.d.size() == 1;
  out.df = static_cast<int>(l.df) - (one_level ? 0 : 1);
  if (scale(l, 0.0) == 0) return out;
  // the shape's profile can be flat or have two minima with 1-3 df per level
  const double theta = one_level || rms == 0 ? 0.0 : minimise_1d([&](double t) { return deviance(l, t); }, 0.0, 1.0);
  const double sigma2 = scale(l, theta);
  out.sd0 = std::sqrt(sigma2 * (1.0 - theta));
  out.cv = rms > 0 ? std::sqrt(sigma2 * theta) / rms : 0.0;
  return out;
}

void share_scatter(std::vector<Observable>& observables, const std::string& test) {
  for (SampleSummary Observable::*side : {&Observable::measured, &Observable::simulated}) {
    std::vector<SampleSummary> levels;
    for (const auto& o : observables)
      if (o.test == test && (o.*side).n >= 2) levels.push_back(o.*side);
    if (levels.size() < 2) continue;
    const ScatterModel model = fit_scatter(levels);
    for (auto& o : observables)
      if (o.test == test && (o.*side).n >= 2) {
        (o.*side).sd = model.sd_at((o.*side).mean);
        (o.*side).df = model.df;
        (o.*side).shared = true;
      }
  }
}

}  // namespace soilcal::doe
