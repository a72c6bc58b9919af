#pragma once
/// Two-sample comparisons from summary statistics.

namespace soilcal::doe {

struct TTestResult {
  double t = 0, df = 0, p = 1;  ///< two-sided p
};

/// Welch's unequal-variance t-test of mean1 = mean2 from (mean, sd, n) of each sample, with the
/// Welch-Satterthwaite degrees of freedom. Throws std::invalid_argument if n < 2 or sd < 0.
TTestResult welch_t_test(double mean1, double sd1, int n1, double mean2, double sd2, int n2);

}  // namespace soilcal::doe
