#include "doe/hypothesis_tests.hpp"

#include <gsl/gsl_cdf.h>

#include <cmath>
#include <stdexcept>

namespace soilcal::doe {

TTestResult welch_t_test(double mean1, double sd1, int n1, double mean2, double sd2, int n2) {
  if (n1 < 2 || n2 < 2) throw std::invalid_argument("welch_t_test: each sample needs n >= 2");
  if (sd1 < 0 || sd2 < 0) throw std::invalid_argument("welch_t_test: standard deviations must be >= 0");
  const double v1 = sd1 * sd1 / n1, v2 = sd2 * sd2 / n2;
  TTestResult r;
  if (v1 + v2 == 0) {  // no scatter at all: equal means or infinitely different
    r.p = mean1 == mean2 ? 1.0 : 0.0;
    return r;
  }
  r.t = (mean1 - mean2) / std::sqrt(v1 + v2);
  // Welch-Satterthwaite
  r.df = (v1 + v2) * (v1 + v2) / (v1 * v1 / (n1 - 1) + v2 * v2 / (n2 - 1));
  r.p = 2.0 * gsl_cdf_tdist_Q(std::abs(r.t), r.df);
  return r;
}

SdInterval sd_confidence_interval(double sd, int n, double level) {
  if (n < 2) throw std::invalid_argument("sd_confidence_interval: needs n >= 2");
  if (!(sd >= 0)) throw std::invalid_argument("sd_confidence_interval: sd must be >= 0");
  if (!(level > 0 && level < 1)) throw std::invalid_argument("sd_confidence_interval: level must be in (0, 1)");
  const double dof = n - 1.0, tail = 0.5 * (1.0 - level), ss = dof * sd * sd;
  return {std::sqrt(ss / gsl_cdf_chisq_Qinv(tail, dof)), std::sqrt(ss / gsl_cdf_chisq_Pinv(tail, dof))};
}

}  // namespace soilcal::doe
