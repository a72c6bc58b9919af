#include "doe/designs/central_composite.hpp"

#include <cmath>
#include <stdexcept>

#include "doe/designs/factorial.hpp"

namespace soilcal::doe {

double ccd_alpha(int factors, CcdAlpha alpha) {
  return alpha == CcdAlpha::face_centered ? 1.0 : std::pow(std::pow(2.0, factors), 0.25);
}

Design central_composite(const std::vector<std::string>& factor_names, CcdAlpha alpha,
                         int center_points) {
  const int k = static_cast<int>(factor_names.size());
  if (k < 2 || k > 8)
    throw std::invalid_argument("central_composite: factors must be 2..8 (got " + std::to_string(k) + ")");
  const Design cube = full_factorial_2level(factor_names);
  const double a = ccd_alpha(k, alpha);
  Eigen::MatrixXd m(cube.runs() + 2 * k, k);
  m.topRows(cube.runs()) = cube.coded;
  m.bottomRows(2 * k).setZero();
  std::vector<PointType> types(cube.runs(), PointType::factorial);
  for (int j = 0; j < k; ++j) {
    m(cube.runs() + 2 * j, j) = -a;
    m(cube.runs() + 2 * j + 1, j) = a;
    types.push_back(PointType::axial);
    types.push_back(PointType::axial);
  }
  Design d = make_design(alpha == CcdAlpha::face_centered ? "ccd_face_centered" : "ccd_rotatable",
                         factor_names, m, types);
  add_center_points(d, center_points);
  return d;
}

}  // namespace soilcal::doe
