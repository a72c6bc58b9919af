#pragma once
/// Analysis of variance of a least-squares fit, laid out as Design-Expert does.

#include <optional>
#include <string>
#include <vector>

#include "doe/least_squares.hpp"

namespace soilcal::doe {

/// One row of an ANOVA table. F and p are set only where the row is tested.
struct AnovaRow {
  std::string source;
  int df = 0;
  double ss = 0, ms = 0;
  std::optional<double> F, p;
};

/// Replicate structure of the runs: lack of fit against pure error (Montgomery 2017, Sec. 6.4).
struct LackOfFit {
  AnovaRow lack_of_fit;  ///< tested against pure error
  AnovaRow pure_error;
  int distinct_points = 0;
};

struct Anova {
  AnovaRow model;               ///< corrected model sum of squares, F against residual
  std::vector<AnovaRow> terms;  ///< partial (type III) SS of each non-intercept term
  AnovaRow residual, total;     ///< total is corrected for the mean
  std::optional<LackOfFit> lack_of_fit;  ///< when some runs are replicated and df allow
  double r2 = 0, adj_r2 = 0;
  std::optional<double> pred_r2;  ///< 1 - PRESS/SS_total; absent when a run has leverage 1
  std::optional<double> press;
  double std_dev = 0, mean = 0, cv_percent = 0;
  double adeq_precision = 0;  ///< (max yhat - min yhat) / sqrt(p sigma^2 / n): signal to noise
  double rmse = 0;            ///< sqrt(RSS / n), the in-sample root-mean-square residual
};

/// Groups runs with equal factor settings (to 1e-9): returns a group id per run.
std::vector<int> replicate_groups(const Eigen::MatrixXd& x);

/// Lack-of-fit test of `fit` on `data`; nullopt when no run is replicated or the model is
/// saturated on the distinct points.
std::optional<LackOfFit> lack_of_fit(const Dataset& data, const Fit& fit);

/// Full ANOVA. Term SS are partial: the increase in RSS when that one term is dropped and the
/// rest refitted (Design-Expert's default "type III - partial").
Anova anova(const Dataset& data, const Fit& fit);

}  // namespace soilcal::doe
