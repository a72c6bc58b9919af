#include "doe/designs/box_behnken.hpp"

#include <stdexcept>

namespace soilcal::doe {
namespace {

using Block = std::vector<int>;

std::vector<Block> blocks_for(int k) {
  if (k == 6)  // Box & Behnken (1960), design for six factors
    return {{0, 1, 3}, {1, 2, 4}, {2, 3, 5}, {0, 3, 4}, {1, 4, 5}, {0, 2, 5}};
  if (k == 7)  // Box & Behnken (1960), design for seven factors (a balanced incomplete block)
    return {{3, 4, 5}, {0, 5, 6}, {1, 4, 6}, {0, 1, 3}, {2, 3, 6}, {0, 2, 4}, {1, 2, 5}};
  std::vector<Block> pairs;
  for (int i = 0; i < k; ++i)
    for (int j = i + 1; j < k; ++j) pairs.push_back({i, j});
  return pairs;
}

}  // namespace

int box_behnken_default_center_points(int factors) { return factors <= 4 ? 5 : 6; }

Design box_behnken(const std::vector<std::string>& factor_names, std::optional<int> center_points) {
  const int k = static_cast<int>(factor_names.size());
  if (k < 3 || k > 7)
    throw std::invalid_argument("box_behnken: factors must be 3..7 (got " + std::to_string(k) + ")");
  std::vector<Eigen::RowVectorXd> rows;
  for (const Block& block : blocks_for(k)) {
    const int b = static_cast<int>(block.size());
    for (int corner = 0; corner < (1 << b); ++corner) {
      Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(k);
      // Standard (Yates) order: the first factor of the block alternates fastest.
      for (int q = 0; q < b; ++q) row(block[q]) = (corner >> q) & 1 ? 1.0 : -1.0;
      rows.push_back(row);
    }
  }
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()), k);
  for (std::size_t i = 0; i < rows.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = rows[i];
  Design d = make_design("box_behnken", factor_names, m,
                         std::vector<PointType>(rows.size(), PointType::edge));
  add_center_points(d, center_points.value_or(box_behnken_default_center_points(k)));
  return d;
}

}  // namespace soilcal::doe
