#include "doe/effect_attribution.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

#include <gsl/gsl_cdf.h>

#include "doe/hypothesis_tests.hpp"
#include "doe/least_squares.hpp"
#include "doe/minimise_1d.hpp"
#include "doe/residual_check.hpp"

namespace soilcal::doe {
namespace {

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw std::invalid_argument(where + ": " + what);
}

double axis(double v, bool log_scale) { return log_scale ? std::log(v) : v; }
double from_axis(double x, bool log_scale) { return log_scale ? std::exp(x) : x; }

/// Piecewise-linear interpolation of ys over ascending xs (clamped to the ends).
double interpolate(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  if (x <= xs.front()) return ys.front();
  if (x >= xs.back()) return ys.back();
  const auto hi = static_cast<std::size_t>(std::upper_bound(xs.begin(), xs.end(), x) - xs.begin());
  const std::size_t lo = hi - 1;
  const double w = (x - xs[lo]) / (xs[hi] - xs[lo]);
  return ys[lo] + w * (ys[hi] - ys[lo]);
}

void check_signature(const EffectSignature& s, std::size_t levels) {
  const std::string where = "signature '" + s.name + "'";
  if (s.values.size() < 2) fail(where, "values needs >= 2 entries");
  if (s.shear_kPa.size() != s.values.size() || s.aor_deg.size() != s.values.size())
    fail(where, "shear_kPa and aor_deg need one entry per value");
  if (s.base_index >= s.values.size()) fail(where, "base_index must be < " + std::to_string(s.values.size()));
  for (std::size_t i = 0; i < s.values.size(); ++i) {
    if (s.shear_kPa[i].size() != levels) fail(where, "shear_kPa[" + std::to_string(i) + "] needs one value per level");
    if (i > 0 && !(s.values[i] > s.values[i - 1])) fail(where, "values must be strictly ascending");
    if (s.log_scale && !(s.values[i] > 0)) fail(where, "log-scale values must be > 0");
  }
}

/// The coded range around x0 in [-1, 1] where inside(x) holds (x0 inside): 200 steps to each end,
/// each crossing bisected 32 times (to ~1e-11); an end still inside at -1 or 1 is open.
struct CodedRange {
  double low = -1, high = 1;
  bool open_low = true, open_high = true;
};
CodedRange range_around(const std::function<bool(double)>& inside, double x0) {
  constexpr int kSteps = 200;
  auto edge = [&](double end, bool& open) {
    double in = x0;
    for (int k = 1; k <= kSteps; ++k) {
      const double x = k == kSteps ? end : x0 + (end - x0) * k / kSteps;
      if (inside(x)) {
        in = x;
        continue;
      }
      double out = x;
      for (int b = 0; b < 32; ++b) {
        const double mid = 0.5 * (in + out);
        (inside(mid) ? in : out) = mid;
      }
      open = false;
      return in;
    }
    return end;
  };
  CodedRange r;
  r.low = edge(-1.0, r.open_low);
  r.high = edge(1.0, r.open_high);
  return r;
}

// The profile interval around the coded optimum c: misfit is -2 ln L up to a constant, so a rise
// of chi2_1(level) bounds the value (Wilks), scaled by the dispersion when the tests conflict
// beyond their noise.
ValueInterval profile_interval(const std::function<double(double)>& misfit, const std::function<bool(double)>& allowed,
                               double c, int df, double level, const std::function<double(double)>& natural) {
  ValueInterval vi;
  vi.level = level;
  const double best = misfit(c);
  vi.dispersion = std::max(1.0, best / df);
  const double limit = best + vi.dispersion * gsl_cdf_chisq_Pinv(level, 1.0);
  const CodedRange r = range_around([&](double x) { return misfit(x) <= limit && allowed(x); }, c);
  vi.low = natural(r.low);
  vi.high = natural(r.high);
  vi.open_low = r.open_low;
  vi.open_high = r.open_high;
  return vi;
}

}  // namespace

Attribution attribute_residual(const ResidualTarget& t, const std::vector<EffectSignature>& signatures,
                               double min_explained_fraction) {
  const std::size_t L = t.normal_stress_kPa.size();
  if (L == 0 || t.residual_kPa.size() != L || t.standard_error_kPa.size() != L)
    fail("residual", "normal_stress_kPa, residual_kPa and standard_error_kPa need one entry per level (>= 1)");
  for (double se : t.standard_error_kPa)
    if (!(se > 0)) fail("residual", "standard_error_kPa must be > 0");
  if (!(t.aor_sd_deg > 0)) fail("residual", "aor_sd_deg must be > 0");

  double ss_before = 0, raw_before = 0;
  for (std::size_t j = 0; j < L; ++j) {
    ss_before += std::pow(t.residual_kPa[j] / t.standard_error_kPa[j], 2);
    raw_before += t.residual_kPa[j] * t.residual_kPa[j];
  }
  // The AoR may not leave the measured band; a base already outside it may not move further out.
  const double aor_limit = std::max(t.aor_sd_deg, std::abs(t.aor_base_deg - t.aor_target_deg));

  Attribution out;
  for (const auto& s : signatures) {
    check_signature(s, L);
    std::vector<double> xs;
    for (double v : s.values) xs.push_back(axis(v, s.log_scale));
    std::vector<std::vector<double>> delta(L);  // delta[j][value]
    std::vector<double> daor;
    for (std::size_t i = 0; i < s.values.size(); ++i) {
      for (std::size_t j = 0; j < L; ++j) delta[j].push_back(s.shear_kPa[i][j] - s.shear_kPa[s.base_index][j]);
      daor.push_back(s.aor_deg[i] - s.aor_deg[s.base_index]);
    }
    auto misfit = [&](double x) {
      double ss = 0;
      for (std::size_t j = 0; j < L; ++j)
        ss += std::pow((t.residual_kPa[j] - interpolate(xs, delta[j], x)) / t.standard_error_kPa[j], 2);
      return ss;
    };
    auto aor_excess = [&](double x) {
      return std::abs(t.aor_base_deg + interpolate(xs, daor, x) - t.aor_target_deg) - aor_limit;
    };
    bool feasible = false;
    const double x = minimise_1d(misfit, aor_excess, xs.front(), xs.back(), feasible);
    CandidateExplanation c;
    c.name = s.name;
    c.parameter = s.parameter;
    c.value = from_axis(x, s.log_scale);
    c.base_value = s.values[s.base_index];
    c.aor_predicted_deg = t.aor_base_deg + interpolate(xs, daor, x);
    c.aor_within_sd = feasible;
    double raw_after = 0;
    for (std::size_t j = 0; j < L; ++j) {
      c.residual_after_kPa.push_back(t.residual_kPa[j] - interpolate(xs, delta[j], x));
      raw_after += c.residual_after_kPa.back() * c.residual_after_kPa.back();
    }
    c.explained_fraction = ss_before > 0 ? 1.0 - misfit(x) / ss_before : 0.0;
    c.rmse_before_kPa = std::sqrt(raw_before / static_cast<double>(L));
    c.rmse_after_kPa = std::sqrt(raw_after / static_cast<double>(L));
    if (!feasible) c.explained_fraction = std::min(c.explained_fraction, 0.0);  // inadmissible
    out.candidates.push_back(std::move(c));
  }
  std::stable_sort(out.candidates.begin(), out.candidates.end(),
                   [](const auto& a, const auto& b) { return a.explained_fraction > b.explained_fraction; });
  if (!out.candidates.empty() && out.candidates.front().explained_fraction >= min_explained_fraction) {
    out.chosen = 0;
    const auto& c = out.candidates.front();
    out.reason = c.name + " explains " + std::to_string(static_cast<int>(std::round(100 * c.explained_fraction))) +
                 "% of the residual (" + c.parameter + " = " + std::to_string(c.value) + ")";
    if (out.candidates.size() > 1)
      out.reason += "; next: " + out.candidates[1].name + " " +
                    std::to_string(static_cast<int>(std::round(100 * out.candidates[1].explained_fraction))) + "%";
  } else {
    out.reason = "no candidate explains at least " +
                 std::to_string(static_cast<int>(std::round(100 * min_explained_fraction))) + "% of the residual";
  }
  return out;
}

PointVariance pooled_point_variance(const std::vector<std::vector<double>>& replicates_per_point) {
  VariancePool pool;
  double n = 0, groups = 0;
  for (const auto& g : replicates_per_point) {
    if (g.size() < 2) continue;
    const SampleSummary s = summarise(g);
    pool.add(s.sd, s.n - 1.0);
    n += s.n;
    groups += 1;
  }
  if (pool.df() == 0) return {};
  return {pool.variance() / (n / groups), pool.df()};
}

EffectSolution solve_effect(const EffectDesign& d, const EffectMeasurement& m, double interval_level) {
  const std::string where = "effect design '" + d.parameter + "'";
  if (!(interval_level > 0 && interval_level < 1)) fail(where, "interval_level must be in (0, 1)");
  const std::size_t n = d.values.size(), L = m.shear_mean_kPa.size();
  if (n < 3) fail(where, "values needs >= 3 entries");
  if (d.shear_kPa.size() != n || d.aor_deg.size() != n) fail(where, "shear_kPa and aor_deg need one entry per value");
  if (L == 0 || m.shear_se_kPa.size() != L) fail(where, "shear_mean_kPa and shear_se_kPa need one entry per level");
  for (double se : m.shear_se_kPa)
    if (!(se > 0)) fail(where, "shear_se_kPa must be > 0");
  if (!(m.aor_sd_deg > 0)) fail(where, "aor_sd_deg must be > 0");
  if (!d.shear_point_variance.empty() && d.shear_point_variance.size() != L)
    fail(where, "shear_point_variance needs one entry per level (or none)");
  std::vector<double> xs;
  for (std::size_t i = 0; i < n; ++i) {
    if (d.shear_kPa[i].size() != L) fail(where, "shear_kPa[" + std::to_string(i) + "] needs one value per level");
    if (d.log_scale && !(d.values[i] > 0)) fail(where, "log-scale values must be > 0");
    xs.push_back(axis(d.values[i], d.log_scale));
  }
  const double lo = *std::min_element(xs.begin(), xs.end()), hi = *std::max_element(xs.begin(), xs.end());
  if (!(hi > lo)) fail(where, "values must not all be equal");
  // Coded axis [-1, 1] keeps the normal equations well conditioned.
  auto code = [&](double x) { return 2.0 * (x - lo) / (hi - lo) - 1.0; };
  Dataset data;
  data.factor_names = {"v"};
  data.x.resize(static_cast<Eigen::Index>(n), 1);
  for (std::size_t i = 0; i < n; ++i) data.x(static_cast<Eigen::Index>(i), 0) = code(xs[i]);
  // Quadratic while a residual degree of freedom remains, else a straight line; the AoR too: a
  // cohesive heap's AoR is flat in surface energy and then climbs a cliff (standard preset:
  // 30.3 deg at 0.57 J/m^2, 32.6 at 0.80, 39.6 at 1.0), where a line through the design puts the
  // target's value at the design's edge. Its scatter enters as the curve's prediction variance.
  const std::string curve_model = n >= 4 ? "quadratic" : "linear";
  std::vector<Fit> shear_fits;
  for (std::size_t j = 0; j < L; ++j) {
    data.y.resize(static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < n; ++i) data.y(static_cast<Eigen::Index>(i)) = d.shear_kPa[i][j];
    shear_fits.push_back(fit_least_squares(data, model_terms(curve_model, data.factor_names)));
  }
  for (std::size_t i = 0; i < n; ++i) data.y(static_cast<Eigen::Index>(i)) = d.aor_deg[i];
  const Fit aor_fit = fit_least_squares(data, model_terms(curve_model, data.factor_names));

  auto at = [](const Fit& f, double c) { return f.predict(Eigen::VectorXd::Constant(1, c)); };
  // Each term's error counts the measurement's variance plus the fitted curve's own at c: the
  // points are seed means, and a curve through scattered points predicts no better than their
  // scatter allows (a hidden friction's AoR points scattered 11 deg about their line, and a
  // band of +- 2.3 deg on that line alone chose 0.07 for a true 0.1). The AoR constraint holds
  // where the curve's 95 % interval reaches the measured band: sd + 2 SE of the curve.
  // sigma^2 is the seeds' own scatter where the design has it: the points share seeds, so their
  // scatter about the curve misses the common part, and a 4-point quadratic leaves it 1 df (the
  // standard preset's hidden friction: residual 0.09 deg^2 on the AoR, pure error 0.57 on 3 df;
  // the curve trusted 6x too much moved the value 0.1 -> 0.129).
  auto curve_variance = [](const Fit& f, const PointVariance& pure, double c) {
    const double s2 = pure.df > 0 ? pure.var : f.sigma2;
    return std::isfinite(s2) ? s2 * f.prediction_variance_factor(Eigen::VectorXd::Constant(1, c)) : 0.0;
  };
  auto shear_pure = [&](std::size_t j) {
    return j < d.shear_point_variance.size() ? d.shear_point_variance[j] : PointVariance{};
  };
  const double aor_mean_variance =
      m.aor_sd_deg * m.aor_sd_deg / static_cast<double>(std::max<std::size_t>(1, m.aor_replicates));
  auto aor_curve_variance = [&](double c) { return curve_variance(aor_fit, d.aor_point_variance, c); };
  auto misfit = [&](double c) {
    double ss = 0;
    for (std::size_t j = 0; j < L; ++j)
      ss += std::pow(m.shear_mean_kPa[j] - at(shear_fits[j], c), 2) /
            (m.shear_se_kPa[j] * m.shear_se_kPa[j] + curve_variance(shear_fits[j], shear_pure(j), c));
    return ss + std::pow(m.aor_mean_deg - at(aor_fit, c), 2) / (aor_mean_variance + aor_curve_variance(c));
  };
  auto aor_excess = [&](double c) {
    return std::abs(at(aor_fit, c) - m.aor_mean_deg) - m.aor_sd_deg - 2.0 * std::sqrt(aor_curve_variance(c));
  };
  bool feasible = false;
  const double c = minimise_1d(misfit, aor_excess, -1.0, 1.0, feasible);
  EffectSolution s;
  auto natural = [&](double coded) { return from_axis(lo + (coded + 1.0) * 0.5 * (hi - lo), d.log_scale); };
  s.value = natural(c);
  for (std::size_t j = 0; j < L; ++j) s.predicted_shear_kPa.push_back(at(shear_fits[j], c));
  s.predicted_aor_deg = at(aor_fit, c);
  s.misfit = misfit(c);
  s.misfit_df = static_cast<int>(L);
  s.misfit_p = gsl_cdf_chisq_Q(s.misfit, s.misfit_df);
  s.aor_within_sd = feasible;
  s.at_bound = std::abs(c) > 0.98;
  s.value_interval = profile_interval(
      misfit, [&](double x) { return !feasible || aor_excess(x) <= 0; }, c, s.misfit_df, interval_level, natural);
  return s;
}

}  // namespace soilcal::doe
