#include "doe/designs/factorial.hpp"

#include <stdexcept>

namespace soilcal::doe {
namespace {

Eigen::MatrixXd levels_grid(int k, const std::vector<double>& levels) {
  const int L = static_cast<int>(levels.size());
  int n = 1;
  for (int j = 0; j < k; ++j) n *= L;
  Eigen::MatrixXd m(n, k);
  for (int i = 0; i < n; ++i) {
    int rest = i;
    for (int j = 0; j < k; ++j, rest /= L) m(i, j) = levels[rest % L];
  }
  return m;
}

void check_factor_count(int k, int max_k, const char* what) {
  if (k < 1 || k > max_k)
    throw std::invalid_argument(std::string(what) + ": factors must be 1.." + std::to_string(max_k) +
                                " (got " + std::to_string(k) + ")");
}

}  // namespace

Design full_factorial_2level(const std::vector<std::string>& factor_names, int center_points) {
  const int k = static_cast<int>(factor_names.size());
  check_factor_count(k, 12, "full_factorial_2level");
  Eigen::MatrixXd m = levels_grid(k, {-1.0, 1.0});
  Design d = make_design("factorial_2k", factor_names, m,
                         std::vector<PointType>(m.rows(), PointType::factorial));
  add_center_points(d, center_points);
  return d;
}

Design full_factorial_3level(const std::vector<std::string>& factor_names) {
  const int k = static_cast<int>(factor_names.size());
  check_factor_count(k, 7, "full_factorial_3level");
  Eigen::MatrixXd m = levels_grid(k, {-1.0, 0.0, 1.0});
  std::vector<PointType> types;
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    const int zeros = static_cast<int>((m.row(i).array() == 0.0).count());
    types.push_back(zeros == k ? PointType::center
                    : zeros == 0 ? PointType::factorial
                                 : PointType::edge);
  }
  return make_design("factorial_3k", factor_names, m, types);
}

}  // namespace soilcal::doe
