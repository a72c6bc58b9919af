#include "doe/design.hpp"

#include <iomanip>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>

namespace soilcal::doe {

const char* to_string(PointType t) {
  switch (t) {
    case PointType::factorial: return "factorial";
    case PointType::axial: return "axial";
    case PointType::edge: return "edge";
    case PointType::center: return "center";
  }
  return "?";
}

Design make_design(std::string kind, std::vector<std::string> factor_names, Eigen::MatrixXd coded,
                   std::vector<PointType> point_types) {
  if (static_cast<Eigen::Index>(factor_names.size()) != coded.cols())
    throw std::invalid_argument("design: " + std::to_string(factor_names.size()) +
                                " factor names for " + std::to_string(coded.cols()) + " columns");
  if (static_cast<Eigen::Index>(point_types.size()) != coded.rows())
    throw std::invalid_argument("design: point types do not match the number of runs");
  Design d{std::move(kind), std::move(factor_names), std::move(coded), std::move(point_types), {}};
  d.run_order.resize(d.runs());
  std::iota(d.run_order.begin(), d.run_order.end(), 1);
  return d;
}

void add_center_points(Design& design, int n) {
  if (n < 0) throw std::invalid_argument("center points must be >= 0 (got " + std::to_string(n) + ")");
  const Eigen::Index old_rows = design.coded.rows();
  design.coded.conservativeResize(old_rows + n, Eigen::NoChange);
  design.coded.bottomRows(n).setZero();
  for (int i = 0; i < n; ++i) {
    design.point_types.push_back(PointType::center);
    design.run_order.push_back(static_cast<int>(old_rows) + i + 1);
  }
}

void randomize_run_order(Design& design, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<int> order(design.runs());
  std::iota(order.begin(), order.end(), 1);
  // Fisher-Yates with rejection sampling for an unbiased index in [0, i].
  for (std::size_t i = order.size(); i > 1; --i) {
    const std::uint64_t bound = i;
    const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() -
                                std::numeric_limits<std::uint64_t>::max() % bound;
    std::uint64_t r;
    do r = rng(); while (r >= limit);
    std::swap(order[i - 1], order[r % bound]);
  }
  design.run_order = order;
}

Eigen::MatrixXd to_natural(const Design& design, const std::vector<Factor>& factors) {
  if (static_cast<int>(factors.size()) > design.factors())
    throw std::invalid_argument("design has " + std::to_string(design.factors()) +
                                " columns but " + std::to_string(factors.size()) + " factors were given");
  Eigen::MatrixXd natural = design.coded;
  for (std::size_t j = 0; j < factors.size(); ++j)
    for (Eigen::Index i = 0; i < natural.rows(); ++i)
      natural(i, j) = factors[j].to_natural(design.coded(i, j));
  return natural;
}

std::string to_csv(const Design& design, const std::vector<Factor>& factors) {
  const Eigen::MatrixXd natural = factors.empty() ? Eigen::MatrixXd() : to_natural(design, factors);
  std::ostringstream out;
  out << std::setprecision(10);
  out << "std_order,run_order,point_type";
  for (const auto& n : design.factor_names) out << ',' << n;
  for (const auto& f : factors) out << ',' << f.name << "_natural";
  out << '\n';
  for (int i = 0; i < design.runs(); ++i) {
    out << i + 1 << ',' << design.run_order[i] << ',' << to_string(design.point_types[i]);
    for (int j = 0; j < design.factors(); ++j) out << ',' << design.coded(i, j);
    for (std::size_t j = 0; j < factors.size(); ++j) out << ',' << natural(i, j);
    out << '\n';
  }
  return out.str();
}

}  // namespace soilcal::doe
