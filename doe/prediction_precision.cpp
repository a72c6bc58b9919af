#include "doe/prediction_precision.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace soilcal::doe {

double max_prediction_variance_factor(const Eigen::MatrixXd& coded, const std::vector<Term>& terms) {
  const Eigen::MatrixXd x = model_matrix(coded, terms);
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(x);
  if (qr.rank() < x.cols())
    throw std::invalid_argument("prediction precision: the design does not estimate all " + std::to_string(x.cols()) +
                                " terms");
  // leverages: the squared row norms of Q's first p columns (H = Q Q')
  const Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(x.rows(), x.cols());
  return q.rowwise().squaredNorm().maxCoeff();
}

int replicates_for_prediction_se(double variance_factor, double sigma, double standard_error, int max_replicates) {
  if (!(variance_factor >= 0) || !(sigma >= 0) || !std::isfinite(sigma))
    throw std::invalid_argument("prediction precision: the variance factor and sigma must be finite and >= 0");
  if (!(standard_error > 0)) throw std::invalid_argument("prediction precision: the standard error must be > 0");
  const double r = std::ceil(variance_factor * (sigma / standard_error) * (sigma / standard_error) - 1e-9);
  return static_cast<int>(std::clamp(r, 1.0, static_cast<double>(std::max(1, max_replicates))));
}

}  // namespace soilcal::doe
