#include "doe/anova.hpp"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace soilcal::doe {
namespace {

void test_against(AnovaRow& row, double ms_error, int df_error) {
  row.ms = row.df > 0 ? row.ss / row.df : 0.0;
  if (row.df <= 0 || df_error <= 0 || !(ms_error > 0)) return;
  row.F = row.ms / ms_error;
  row.p = gsl_cdf_fdist_Q(*row.F, row.df, df_error);
}

}  // namespace

std::vector<int> replicate_groups(const Eigen::MatrixXd& x) {
  std::vector<int> group(static_cast<std::size_t>(x.rows()), -1);
  int next = 0;
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    if (group[static_cast<std::size_t>(i)] >= 0) continue;
    group[static_cast<std::size_t>(i)] = next;
    for (Eigen::Index j = i + 1; j < x.rows(); ++j)
      if (group[static_cast<std::size_t>(j)] < 0 && (x.row(i) - x.row(j)).cwiseAbs().maxCoeff() <= 1e-9)
        group[static_cast<std::size_t>(j)] = next;
    ++next;
  }
  return group;
}

std::optional<LackOfFit> lack_of_fit(const Dataset& data, const Fit& fit) {
  const std::vector<int> group = replicate_groups(data.x);
  const int m = group.empty() ? 0 : *std::max_element(group.begin(), group.end()) + 1;
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(m), count = Eigen::VectorXd::Zero(m);
  for (std::size_t i = 0; i < group.size(); ++i) {
    sum(group[i]) += data.y(static_cast<Eigen::Index>(i));
    count(group[i]) += 1;
  }
  double ss_pe = 0;
  for (std::size_t i = 0; i < group.size(); ++i) {
    const double d = data.y(static_cast<Eigen::Index>(i)) - sum(group[i]) / count(group[i]);
    ss_pe += d * d;
  }
  LackOfFit lof;
  lof.distinct_points = m;
  lof.pure_error = {"Pure Error", fit.n - m, ss_pe, 0, {}, {}};
  lof.lack_of_fit = {"Lack of Fit", fit.df_residual - lof.pure_error.df, fit.rss - ss_pe, 0, {}, {}};
  if (lof.pure_error.df <= 0 || lof.lack_of_fit.df <= 0) return std::nullopt;
  lof.pure_error.ms = ss_pe / lof.pure_error.df;
  test_against(lof.lack_of_fit, lof.pure_error.ms, lof.pure_error.df);
  return lof;
}

Anova anova(const Dataset& data, const Fit& fit) {
  Anova a;
  const int n = fit.n, p = fit.parameters();
  a.mean = data.y.mean();
  const double ss_total = (data.y.array() - a.mean).square().sum();
  a.total = {"Cor Total", n - 1, ss_total, ss_total / std::max(1, n - 1), {}, {}};
  a.residual = {"Residual", fit.df_residual, fit.rss, fit.sigma2, {}, {}};
  a.model = {"Model", p - 1, ss_total - fit.rss, 0, {}, {}};
  test_against(a.model, fit.sigma2, fit.df_residual);

  for (std::size_t c = 0; c < fit.terms.size(); ++c) {
    if (fit.terms[c].is_intercept()) continue;
    std::vector<Term> reduced = fit.terms;
    reduced.erase(reduced.begin() + static_cast<std::ptrdiff_t>(c));
    const Fit without = fit_least_squares(data, reduced);
    AnovaRow row{fit.terms[c].name(fit.factor_names), 1, without.rss - fit.rss, 0, {}, {}};
    test_against(row, fit.sigma2, fit.df_residual);
    a.terms.push_back(row);
  }
  a.lack_of_fit = lack_of_fit(data, fit);

  a.r2 = ss_total > 0 ? 1.0 - fit.rss / ss_total : 0.0;
  a.adj_r2 = fit.df_residual > 0 && ss_total > 0 ? 1.0 - fit.sigma2 / (ss_total / (n - 1))
                                                 : std::numeric_limits<double>::quiet_NaN();
  // PRESS from the leverages: the leave-one-out residual is e_i / (1 - h_ii).
  if ((fit.leverage.array() < 1.0 - 1e-10).all()) {
    a.press = (fit.residuals.array() / (1.0 - fit.leverage.array())).square().sum();
    if (ss_total > 0) a.pred_r2 = 1.0 - *a.press / ss_total;
  }
  a.std_dev = std::sqrt(fit.sigma2);
  a.cv_percent = 100.0 * a.std_dev / std::abs(a.mean);
  // Design-Expert's adequate precision: the range of predictions over the design points against
  // the average standard error of prediction, whose variance averages p sigma^2 / n.
  a.adeq_precision = (fit.fitted.maxCoeff() - fit.fitted.minCoeff()) / std::sqrt(p * fit.sigma2 / n);
  a.rmse = std::sqrt(fit.rss / n);
  return a;
}

}  // namespace soilcal::doe
