#pragma once
/// How precisely a fitted response surface predicts, and how many replicates of its design make
/// it precise enough.
///
/// The mean prediction of a least-squares fit at x has variance sigma^2 x' (X'X)^-1 x; at a run of
/// the design that factor is the run's leverage, and the leverages sum to the model's p terms.
/// Replicating every run r times divides (X'X)^-1, so the factor, by r (Myers, Montgomery &
/// Anderson-Cook, Response Surface Methodology, 4th ed., Sec. 8.2: the prediction variance of a
/// design; a Box-Behnken design predicts its centre from the centre runs alone, 1 / n_c).

#include <Eigen/Dense>
#include <vector>

#include "doe/term.hpp"

namespace soilcal::doe {

/// The largest variance factor x' (X'X)^-1 x of the mean prediction over the runs of a design
/// (`coded`: runs x factors, one replicate of each) for the model `terms`. Throws
/// std::invalid_argument when the design does not estimate every term.
double max_prediction_variance_factor(const Eigen::MatrixXd& coded, const std::vector<Term>& terms);

/// The fewest replicates r of every run so that sigma sqrt(factor / r) <= standard_error,
/// at least 1 and at most max_replicates.
int replicates_for_prediction_se(double variance_factor, double sigma, double standard_error, int max_replicates);

}  // namespace soilcal::doe
