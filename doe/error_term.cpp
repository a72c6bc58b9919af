#include "doe/error_term.hpp"

#include <gsl/gsl_cdf.h>

#include <cmath>

namespace soilcal::doe {

ErrorTerm error_term(const Anova& anova, double alpha) {
  ErrorTerm e{"residual", anova.residual.ms > 0 ? std::sqrt(anova.residual.ms) : 0.0, anova.residual.df, {}};
  if (!anova.lack_of_fit) return e;
  const LackOfFit& lof = *anova.lack_of_fit;
  e.lack_of_fit_p = lof.lack_of_fit.p;
  if (lof.lack_of_fit.p && *lof.lack_of_fit.p < alpha && lof.pure_error.df >= 1 && lof.pure_error.ms > 0)
    e = {"pure_error", std::sqrt(lof.pure_error.ms), lof.pure_error.df, lof.lack_of_fit.p};
  return e;
}

std::vector<Coefficient> tested_against(const Fit& fit, const ErrorTerm& error) {
  std::vector<Coefficient> out = fit.coefficients;
  if (error.source == "residual" || !(fit.sigma2 > 0) || error.df < 1) return out;
  const double scale = error.sd / std::sqrt(fit.sigma2);
  const double t95 = gsl_cdf_tdist_Qinv(0.025, error.df);
  for (Coefficient& c : out) {
    c.std_error *= scale;
    c.t = c.std_error > 0 ? c.estimate / c.std_error : 0.0;
    c.p = 2.0 * gsl_cdf_tdist_Q(std::abs(c.t), error.df);
    c.ci95_low = c.estimate - t95 * c.std_error;
    c.ci95_high = c.estimate + t95 * c.std_error;
  }
  return out;
}

}  // namespace soilcal::doe
