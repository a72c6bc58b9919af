#include "doe/least_squares.hpp"

#include <gsl/gsl_cdf.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace soilcal::doe {

void Dataset::validate() const {
  if (static_cast<Eigen::Index>(factor_names.size()) != x.cols())
    throw std::invalid_argument("dataset: " + std::to_string(factor_names.size()) +
                                " factor names for " + std::to_string(x.cols()) + " columns");
  if (x.rows() != y.size())
    throw std::invalid_argument("dataset: " + std::to_string(x.rows()) + " runs but " +
                                std::to_string(y.size()) + " responses");
  if (!x.allFinite() || !y.allFinite()) throw std::invalid_argument("dataset: values must be finite");
}

double Fit::predict(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  double v = 0;
  for (std::size_t c = 0; c < terms.size(); ++c) v += beta(static_cast<Eigen::Index>(c)) * terms[c].evaluate(x);
  return v;
}

Eigen::VectorXd Fit::gradient(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(x.size());
  for (std::size_t c = 0; c < terms.size(); ++c)
    for (Eigen::Index j = 0; j < x.size(); ++j)
      g(j) += beta(static_cast<Eigen::Index>(c)) * terms[c].derivative(x, static_cast<int>(j));
  return g;
}

double Fit::prediction_variance_factor(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  Eigen::VectorXd x0(static_cast<Eigen::Index>(terms.size()));
  for (std::size_t c = 0; c < terms.size(); ++c) x0(static_cast<Eigen::Index>(c)) = terms[c].evaluate(x);
  return x0.dot(xtx_inverse * x0);
}

namespace {

// Relative tolerance for calling a column a linear combination of the earlier ones.
constexpr double kAliasTolerance = 1e-9;

bool in_span(const Eigen::MatrixXd& basis, const Eigen::VectorXd& column) {
  const double norm = column.norm();
  if (norm == 0.0) return true;
  if (basis.cols() == 0) return false;
  const Eigen::VectorXd coef = basis.colPivHouseholderQr().solve(column);
  return (column - basis * coef).norm() <= kAliasTolerance * norm;
}

}  // namespace

Fit fit_least_squares(const Dataset& data, const std::vector<Term>& requested) {
  data.validate();
  if (requested.empty()) throw std::invalid_argument("fit: the model has no terms");
  for (const Term& t : requested)
    if (t.exponents.size() != data.factor_names.size())
      throw std::invalid_argument("fit: a term does not match the dataset's factor count");

  Fit fit;
  fit.factor_names = data.factor_names;
  fit.n = static_cast<int>(data.y.size());
  const Eigen::MatrixXd full = model_matrix(data.x, requested);

  // Keep columns in model order, dropping each one already spanned by those kept before it.
  Eigen::MatrixXd X(full.rows(), 0);
  for (std::size_t c = 0; c < requested.size(); ++c) {
    const Eigen::VectorXd col = full.col(static_cast<Eigen::Index>(c));
    if (in_span(X, col)) {
      fit.aliased_terms.push_back(requested[c].name(data.factor_names));
      continue;
    }
    X.conservativeResize(Eigen::NoChange, X.cols() + 1);
    X.col(X.cols() - 1) = col;
    fit.terms.push_back(requested[c]);
  }
  const int p = static_cast<int>(X.cols());
  // A fit needs at least one residual degree of freedom for any inference.
  if (fit.n <= p)
    throw std::invalid_argument("fit: " + std::to_string(fit.n) + " runs are too few for a model of " +
                                std::to_string(requested.size()) + " terms (" + std::to_string(p) +
                                " estimable); need more than " + std::to_string(p) + " runs");

  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(X);
  fit.beta = qr.solve(data.y);
  const Eigen::MatrixXd R = qr.matrixQR().topLeftCorner(p, p).triangularView<Eigen::Upper>();
  const Eigen::MatrixXd R_inv = R.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(p, p));
  fit.xtx_inverse = R_inv * R_inv.transpose();
  fit.fitted = X * fit.beta;
  fit.residuals = data.y - fit.fitted;
  fit.rss = fit.residuals.squaredNorm();
  fit.df_residual = fit.n - p;
  fit.sigma2 = fit.df_residual > 0 ? fit.rss / fit.df_residual : std::numeric_limits<double>::quiet_NaN();
  fit.leverage = (X * fit.xtx_inverse).cwiseProduct(X).rowwise().sum();

  Eigen::MatrixXd unit = X;
  for (Eigen::Index c = 0; c < unit.cols(); ++c) unit.col(c).normalize();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(unit);
  fit.condition_number = svd.singularValues()(0) / svd.singularValues()(p - 1);

  // VIF_j = diag((X'X)^-1)_jj * ||x_j - mean||^2 for centred columns (non-intercept terms).
  const double t_crit = fit.df_residual > 0 ? gsl_cdf_tdist_Pinv(0.975, fit.df_residual)
                                            : std::numeric_limits<double>::quiet_NaN();
  for (int c = 0; c < p; ++c) {
    Coefficient k;
    k.name = fit.terms[static_cast<std::size_t>(c)].name(data.factor_names);
    k.estimate = fit.beta(c);
    k.std_error = std::sqrt(fit.sigma2 * fit.xtx_inverse(c, c));
    k.t = k.estimate / k.std_error;
    k.p = fit.df_residual > 0 ? 2.0 * gsl_cdf_tdist_Q(std::abs(k.t), fit.df_residual)
                              : std::numeric_limits<double>::quiet_NaN();
    k.ci95_low = k.estimate - t_crit * k.std_error;
    k.ci95_high = k.estimate + t_crit * k.std_error;
    if (!fit.terms[static_cast<std::size_t>(c)].is_intercept()) {
      const Eigen::VectorXd centred = X.col(c).array() - X.col(c).mean();
      k.vif = fit.xtx_inverse(c, c) * centred.squaredNorm();
    }
    fit.coefficients.push_back(k);
  }
  return fit;
}

}  // namespace soilcal::doe
