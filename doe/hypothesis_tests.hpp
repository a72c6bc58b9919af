#pragma once
/// Two-sample comparisons from summary statistics, and variances pooled over samples.

#include <cmath>

namespace soilcal::doe {

/// Variances pooled by their degrees of freedom, s^2 = sum df_i s_i^2 / sum df_i: one
/// population's variance from several samples of it (Montgomery, Design and Analysis of
/// Experiments, Sec. 2.4.1, the pooled estimator of the two-sample t-test, for k samples).
class VariancePool {
 public:
  /// One sample's sd on df degrees of freedom; df <= 0 adds nothing.
  void add(double sd, double df) {
    if (!(df > 0)) return;
    ss_ += df * sd * sd;
    df_ += df;
  }
  double df() const { return df_; }
  double variance() const { return df_ > 0 ? ss_ / df_ : 0.0; }  ///< 0 while nothing was added
  double sd() const { return std::sqrt(variance()); }

 private:
  double ss_ = 0, df_ = 0;
};

struct TTestResult {
  double t = 0, df = 0, p = 1;  ///< two-sided p
};

/// Welch's unequal-variance t-test of mean1 = mean2 from (mean, sd, n) of each sample, with the
/// Welch-Satterthwaite degrees of freedom. Throws std::invalid_argument if n < 2 or sd < 0.
TTestResult welch_t_test(double mean1, double sd1, int n1, double mean2, double sd2, int n2);

struct SdInterval {
  double low = 0, high = 0;
};

/// Two-sided confidence interval of a normal population's sd from a sample sd of n values:
/// sqrt((n - 1) s^2 / chi2_{(1 + level) / 2}) .. sqrt((n - 1) s^2 / chi2_{(1 - level) / 2}), n - 1
/// degrees of freedom (Montgomery, Applied Statistics and Probability for Engineers, Sec. 8.3).
/// Throws std::invalid_argument if n < 2, sd < 0 or level is not in (0, 1).
SdInterval sd_confidence_interval(double sd, int n, double level = 0.95);

}  // namespace soilcal::doe
