#pragma once
/// Ordinary least squares of a polynomial model, as an immutable result (after GSL multifit).

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "doe/term.hpp"

namespace soilcal::doe {

/// Observations: factor settings (runs x factors, usually coded) and one response per run.
struct Dataset {
  std::vector<std::string> factor_names;
  Eigen::MatrixXd x;
  Eigen::VectorXd y;
  std::string response_name = "y";

  /// Throws std::invalid_argument if the dimensions disagree or a value is not finite.
  void validate() const;
};

/// One estimated coefficient with its inference (t with the residual degrees of freedom).
struct Coefficient {
  std::string name;
  double estimate = 0, std_error = 0, t = 0, p = 0, ci95_low = 0, ci95_high = 0;
  double vif = 1;  ///< variance inflation factor (1 for orthogonal columns)
};

struct Fit {
  std::vector<std::string> factor_names;
  std::vector<Term> terms;                 ///< estimable terms, in model order, intercept first
  std::vector<std::string> aliased_terms;  ///< requested terms dropped as linear combinations of earlier ones
  std::vector<Coefficient> coefficients;   ///< one per entry of `terms`
  Eigen::VectorXd beta;
  Eigen::MatrixXd xtx_inverse;             ///< (X'X)^-1; covariance of beta is sigma2 * this
  Eigen::VectorXd fitted, residuals, leverage;
  double rss = 0;       ///< residual sum of squares
  double sigma2 = 0;    ///< residual mean square (NaN when df_residual = 0)
  int n = 0, df_residual = 0;
  double condition_number = 1;  ///< of X with unit-length columns

  double predict(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  Eigen::VectorXd gradient(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  /// Variance factor x0' (X'X)^-1 x0 of the mean prediction at x (multiply by sigma2).
  double prediction_variance_factor(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  int parameters() const { return static_cast<int>(terms.size()); }
};

/// Fits `terms` to `data` by Householder QR. Columns that are (numerically) linear combinations
/// of earlier columns are not estimable from this design: they are dropped and named in
/// `aliased_terms`, as Design-Expert reports "aliased" terms. Throws std::invalid_argument, naming
/// both counts, when the runs leave no residual degree of freedom for the estimable terms.
Fit fit_least_squares(const Dataset& data, const std::vector<Term>& terms);

}  // namespace soilcal::doe
