#include "doe/residual_check.hpp"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_statistics_double.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace soilcal::doe {
namespace {

/// The chi2(1) quantile with upper tail p; p is kept inside (1e-15, 1) where GSL's inverse is exact.
double chi2_of_p(double p, double df = 1.0) { return gsl_cdf_chisq_Qinv(std::clamp(p, 1e-15, 1.0 - 1e-15), df); }

/// One side's variance summed over a test's levels, and its df: the levels' variances are one
/// scaled chi2 estimate (perfectly correlated), so sd(sum) = sum_j v_j sqrt(2 / df_j) and
/// df = (sum v)^2 / (sum_j v_j / sqrt(df_j))^2 (each level's df as given: effect_evidence.cpp
/// adds a known variance to some and raises their df).
struct SummedVariance {
  double v = 0, root = 0;  ///< root: sum_j v_j / sqrt(df_j)
  void add(double vj, double dfj) {
    v += vj;
    if (vj > 0) root += vj / std::sqrt(dfj);
  }
  /// v^2 / df, the term of Satterthwaite's denominator; 0 for no variance.
  double term() const { return root * root; }
};

/// The F test of a test whose levels share one scatter model (residual_check.hpp).
void f_test(TestResidual& t, const std::vector<Observable>& obs, const std::vector<ObservableResidual>& res) {
  double q = 0;
  SummedVariance measured, simulated;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    if (obs[i].test != t.test) continue;
    const Observable& o = obs[i];
    q += res[i].residual * res[i].residual / (res[i].standard_error * res[i].standard_error);
    measured.add(o.measured.sd * o.measured.sd / o.measured.n, sd_df(o.measured));
    if (o.simulated.n >= 2) simulated.add(o.simulated.sd * o.simulated.sd / o.simulated.n, sd_df(o.simulated));
  }
  const double v = measured.v + simulated.v;
  t.F = q / t.levels;
  t.F_df = v * v / (measured.term() + simulated.term());
  t.p = gsl_cdf_fdist_Q(t.F, t.levels, t.F_df);
  t.chi2 = chi2_of_p(t.p, t.levels);
}

bool shares_scatter(const TestResidual& t, const std::vector<Observable>& obs) {
  return t.levels >= 2 && std::all_of(obs.begin(), obs.end(),
                                      [&](const Observable& o) { return o.test != t.test || o.measured.shared; });
}

}  // namespace

SampleSummary summarise(const std::vector<double>& x) {
  if (x.empty()) throw std::invalid_argument("summarise: needs >= 1 replicate");
  for (double v : x)
    if (!std::isfinite(v)) throw std::invalid_argument("summarise: replicates must be finite");
  const double mean = gsl_stats_mean(x.data(), 1, x.size());
  const double sd = x.size() > 1 ? gsl_stats_sd_m(x.data(), 1, x.size(), mean) : 0.0;
  return {mean, sd, static_cast<int>(x.size())};
}

TTestResult residual_t_test(const Observable& o) {
  // Welch (1947): df = (v_m + v_s)^2 / (v_m^2 / df_m + v_s^2 / df_s), v = sd^2 / n.
  const double vm = o.measured.sd * o.measured.sd / o.measured.n;
  const double vs = o.simulated.n >= 2 ? o.simulated.sd * o.simulated.sd / o.simulated.n : 0.0;
  const double denominator = vm * vm / sd_df(o.measured) + (vs > 0 ? vs * vs / sd_df(o.simulated) : 0.0);
  TTestResult r;
  r.df = denominator > 0 ? (vm + vs) * (vm + vs) / denominator : sd_df(o.measured);
  r.t = (o.measured.mean - o.simulated.mean) / std::sqrt(vm + vs);
  r.p = 2.0 * gsl_cdf_tdist_Q(std::abs(r.t), r.df);
  return r;
}

void check_observable(const Observable& o, std::size_t i) {
  const std::string where = "observables[" + std::to_string(i) + "] ('" + o.test + "')";
  auto require = [&](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument(where + ": " + what);
  };
  require(!o.test.empty(), "test must be named");
  require(o.measured.n >= 2, "measured.n must be >= 2");
  require(o.measured.sd > 0 && std::isfinite(o.measured.sd), "measured.sd must be > 0");
  require(std::isfinite(o.measured.mean) && std::isfinite(o.simulated.mean), "means must be finite");
  require(std::isfinite(o.normal_stress_kPa), "normal_stress_kPa must be finite");
  require(o.simulated.n >= 1, "simulated.n must be >= 1");
  require(o.simulated.sd >= 0 && std::isfinite(o.simulated.sd), "simulated.sd must be >= 0");
}

double residual_variance(const Observable& o) {
  double v = o.measured.sd * o.measured.sd / o.measured.n;
  if (o.simulated.n >= 2) v += o.simulated.sd * o.simulated.sd / o.simulated.n;
  return v;
}

int simulated_seeds_for(int measured_n, int at_least, int at_most) {
  return std::clamp((std::max(measured_n, 0) + 1) / 2, at_least, std::max(at_least, at_most));
}

double significance_margin(const ResidualCheck& check) {
  double margin = check.joint_p / check.alpha;
  for (const auto& t : check.tests)
    if (t.significant) margin = std::min(margin, t.p / (check.alpha / static_cast<double>(check.tests.size())));
  return check.significant ? margin : std::max(margin, 1.0);
}

ResidualCheck check_residual(const std::vector<Observable>& observables, double alpha) {
  if (observables.empty()) throw std::invalid_argument("observables: needs >= 1 entry");
  if (!(alpha > 0 && alpha < 1)) throw std::invalid_argument("alpha must be in (0, 1)");
  ResidualCheck out;
  out.alpha = alpha;
  for (std::size_t i = 0; i < observables.size(); ++i) {
    const Observable& o = observables[i];
    check_observable(o, i);
    const TTestResult t = residual_t_test(o);
    ObservableResidual r{o.test,
                         o.normal_stress_kPa,
                         o.measured.mean - o.simulated.mean,
                         std::sqrt(residual_variance(o)),
                         t.t,
                         t.df,
                         t.p,
                         chi2_of_p(t.p),
                         false};
    r.significant = r.p < alpha / static_cast<double>(observables.size());
    auto test = std::find_if(out.tests.begin(), out.tests.end(), [&](const auto& x) { return x.test == o.test; });
    if (test == out.tests.end()) test = out.tests.insert(out.tests.end(), TestResidual{o.test});
    test->levels += 1;
    test->chi2 += r.chi2;
    out.observables.push_back(r);
  }
  out.joint_df = static_cast<int>(observables.size());
  for (auto& t : out.tests) {
    if (shares_scatter(t, observables)) f_test(t, observables, out.observables);
    else t.p = gsl_cdf_chisq_Q(t.chi2, t.levels);
    out.joint_chi2 += t.chi2;
  }
  out.joint_p = gsl_cdf_chisq_Q(out.joint_chi2, out.joint_df);
  for (auto& t : out.tests) {
    t.significant = t.p < alpha / static_cast<double>(out.tests.size());
    if (t.significant) out.failed_tests.push_back(t.test);
  }
  out.significant = !out.failed_tests.empty() || out.joint_p < alpha;
  if (out.significant && out.failed_tests.empty())
    out.failed_tests.push_back(std::min_element(out.tests.begin(), out.tests.end(), [](const auto& a, const auto& b) {
                                 return a.p < b.p;
                               })->test);
  return out;
}

}  // namespace soilcal::doe
