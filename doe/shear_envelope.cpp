#include "doe/shear_envelope.hpp"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <stdexcept>

#include "doe/hypothesis_tests.hpp"
#include "doe/least_squares.hpp"

namespace soilcal::doe {
namespace {

Dataset dataset(const std::vector<StrengthObservation>& obs, std::vector<std::string> names) {
  Dataset d;
  d.factor_names = std::move(names);
  d.response_name = "tau_kPa";
  d.x.resize(static_cast<Eigen::Index>(obs.size()), static_cast<Eigen::Index>(d.factor_names.size()));
  d.y.resize(static_cast<Eigen::Index>(obs.size()));
  for (std::size_t i = 0; i < obs.size(); ++i) {
    d.x(static_cast<Eigen::Index>(i), 0) = obs[i].normal_stress_kPa;
    d.y(static_cast<Eigen::Index>(i)) = obs[i].shear_kPa;
  }
  return d;
}

struct Level {
  double mean = 0, sd = 0;
  int n = 0;
};

std::map<double, Level> by_level(const std::vector<StrengthObservation>& obs) {
  std::map<double, std::vector<double>> values;
  for (const auto& o : obs) values[o.normal_stress_kPa].push_back(o.shear_kPa);
  std::map<double, Level> out;
  for (const auto& [sigma, v] : values) {
    Level l;
    l.n = static_cast<int>(v.size());
    for (double x : v) l.mean += x / l.n;
    double ss = 0;
    for (double x : v) ss += (x - l.mean) * (x - l.mean);
    l.sd = l.n > 1 ? std::sqrt(ss / (l.n - 1)) : 0.0;
    out[sigma] = l;
  }
  return out;
}

}  // namespace

namespace {

// Two points leave no residual: the line through them, with no standard errors.
MohrCoulombEstimate line_through(const StrengthObservation& a, const StrengthObservation& b) {
  MohrCoulombEstimate m;
  m.tan_phi = (b.shear_kPa - a.shear_kPa) / (b.normal_stress_kPa - a.normal_stress_kPa);
  m.cohesion_kPa = a.shear_kPa - m.tan_phi * a.normal_stress_kPa;
  m.cohesion_se_kPa = m.tan_phi_se = std::numeric_limits<double>::quiet_NaN();
  m.friction_angle_deg = std::atan(m.tan_phi) * 180.0 / std::numbers::pi;
  m.r2 = 1.0;
  m.n = 2;
  return m;
}

}  // namespace

MohrCoulombEstimate fit_envelope(const std::vector<StrengthObservation>& obs) {
  std::set<double> levels;
  for (const auto& o : obs) levels.insert(o.normal_stress_kPa);
  if (obs.size() < 2 || levels.size() < 2)
    throw std::invalid_argument("Mohr-Coulomb fit: needs >= 2 observations at >= 2 normal stresses (got " +
                                std::to_string(obs.size()) + " at " + std::to_string(levels.size()) + ")");
  if (obs.size() == 2) return line_through(obs[0], obs[1]);
  const Dataset d = dataset(obs, {"sigma"});
  const Fit f = fit_least_squares(d, model_terms("linear", d.factor_names));
  MohrCoulombEstimate m;
  m.cohesion_kPa = f.coefficients[0].estimate;
  m.cohesion_se_kPa = f.coefficients[0].std_error;
  m.tan_phi = f.coefficients[1].estimate;
  m.tan_phi_se = f.coefficients[1].std_error;
  m.friction_angle_deg = std::atan(m.tan_phi) * 180.0 / std::numbers::pi;
  const double mean = d.y.mean();
  const double tss = (d.y.array() - mean).square().sum();
  m.r2 = tss > 0 ? 1.0 - f.rss / tss : 1.0;
  m.n = f.n;
  return m;
}

EnvelopeComparison compare_envelopes(const std::vector<StrengthObservation>& measured,
                                     const std::vector<StrengthObservation>& simulated, double alpha) {
  if (!(alpha > 0 && alpha < 1)) throw std::invalid_argument("alpha must be in (0, 1)");
  EnvelopeComparison out;
  out.alpha = alpha;
  // Each side needs a residual of its own (its standard errors enter the comparison).
  if (measured.size() < 3 || simulated.size() < 3)
    throw std::invalid_argument("envelope comparison: needs >= 3 observations on each side (got " +
                                std::to_string(measured.size()) + " measured, " + std::to_string(simulated.size()) +
                                " simulated)");
  out.measured = fit_envelope(measured);
  out.simulated = fit_envelope(simulated);

  // Pooled regression with the indicator: factors sigma (A) and I (B), terms 1, A, B, A*B.
  std::vector<StrengthObservation> all = simulated;
  all.insert(all.end(), measured.begin(), measured.end());
  Dataset d = dataset(all, {"sigma", "I"});
  for (std::size_t i = 0; i < all.size(); ++i) d.x(static_cast<Eigen::Index>(i), 1) = i < simulated.size() ? 0.0 : 1.0;
  const Fit full = fit_least_squares(d, model_terms("sigma+I+sigma*I", d.factor_names));
  const Fit reduced = fit_least_squares(d, model_terms("sigma", d.factor_names));
  if (full.parameters() != 4 || full.df_residual < 1)
    throw std::invalid_argument("envelope comparison: too few observations for the indicator regression");
  out.df_residual = full.df_residual;
  out.cohesion_offset_kPa = full.coefficients[2].estimate;
  out.cohesion_offset_se_kPa = full.coefficients[2].std_error;
  out.cohesion_offset_p = full.coefficients[2].p;
  out.slope_offset = full.coefficients[3].estimate;
  out.slope_offset_se = full.coefficients[3].std_error;
  out.slope_offset_p = full.coefficients[3].p;
  out.joint_F = ((reduced.rss - full.rss) / 2.0) / full.sigma2;
  out.joint_p = gsl_cdf_fdist_Q(out.joint_F, 2.0, full.df_residual);

  // Level by level (Bonferroni over the levels).
  const auto meas = by_level(measured);
  const auto sim = by_level(simulated);
  double ss = 0, ss_floor = 0;
  bool any = false;
  for (const auto& [sigma, s] : sim) {
    auto m = meas.lower_bound(sigma - 1e-6);
    if (m == meas.end() || std::abs(m->first - sigma) > 1e-6)
      throw std::invalid_argument("envelope comparison: no measurement at normal stress " + std::to_string(sigma) +
                                  " kPa");
    LevelResidual l;
    l.normal_stress_kPa = sigma;
    l.measured_mean_kPa = m->second.mean;
    l.measured_sd_kPa = m->second.sd;
    l.measured_n = m->second.n;
    l.simulated_mean_kPa = s.mean;
    l.simulated_sd_kPa = s.sd;
    l.simulated_n = s.n;
    l.residual_kPa = l.measured_mean_kPa - l.simulated_mean_kPa;
    l.relative_error = l.measured_mean_kPa != 0 ? -l.residual_kPa / l.measured_mean_kPa : 0.0;
    if (l.measured_n >= 2 && l.simulated_n >= 2) {
      const TTestResult t = welch_t_test(l.measured_mean_kPa, l.measured_sd_kPa, l.measured_n, l.simulated_mean_kPa,
                                         l.simulated_sd_kPa, l.simulated_n);
      l.p = t.p;
      l.standard_error_kPa = std::sqrt(l.measured_sd_kPa * l.measured_sd_kPa / l.measured_n +
                                       l.simulated_sd_kPa * l.simulated_sd_kPa / l.simulated_n);
    } else if (l.measured_n >= 2) {  // one simulation: its seed scatter is unknown here
      l.standard_error_kPa = l.measured_sd_kPa / std::sqrt(l.measured_n);
      const double t = l.standard_error_kPa > 0 ? l.residual_kPa / l.standard_error_kPa : 0.0;
      l.p = l.standard_error_kPa > 0 ? 2.0 * gsl_cdf_tdist_Q(std::abs(t), l.measured_n - 1)
                                     : (l.residual_kPa != 0 ? 0.0 : 1.0);
    }
    l.significant = l.p < alpha / static_cast<double>(sim.size());
    any = any || l.significant;
    ss += l.residual_kPa * l.residual_kPa;
    ss_floor += l.standard_error_kPa * l.standard_error_kPa;
    out.max_relative_error = std::max(out.max_relative_error, std::abs(l.relative_error));
    out.levels.push_back(l);
  }
  out.rmse_kPa = std::sqrt(ss / static_cast<double>(out.levels.size()));
  out.rmse_floor_kPa = std::sqrt(ss_floor / static_cast<double>(out.levels.size()));
  out.significant = out.joint_p < alpha || any;
  return out;
}

}  // namespace soilcal::doe
