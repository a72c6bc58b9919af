#include "doe/designs/plackett_burman.hpp"

#include <map>
#include <stdexcept>

namespace soilcal::doe {
namespace {

// Generator (first) rows from Plackett & Burman (1946), Table of cyclic designs.
const std::map<int, std::string>& generators() {
  static const std::map<int, std::string> g{
      {8, "+++-+--"},
      {12, "++-+++---+-"},
      {16, "++++-+-++--+---"},
      {20, "++--++++-+-+----++-"},
      {24, "+++++-+-++--++--+-+----"},
  };
  return g;
}

}  // namespace

Design plackett_burman(const std::vector<std::string>& factor_names, int runs, int center_points) {
  const auto it = generators().find(runs);
  if (it == generators().end())
    throw std::invalid_argument("plackett_burman: runs must be one of 8, 12, 16, 20, 24 (got " +
                                std::to_string(runs) + ")");
  const int columns = runs - 1;
  const int k = static_cast<int>(factor_names.size());
  if (k < 1 || k > columns)
    throw std::invalid_argument("plackett_burman: " + std::to_string(runs) + " runs take 1.." +
                                std::to_string(columns) + " factors (got " + std::to_string(k) + ")");
  const std::string& gen = it->second;
  Eigen::MatrixXd m(runs, columns);
  for (int r = 0; r < columns; ++r)
    for (int c = 0; c < columns; ++c)  // row r is the generator shifted right r places
      m(r, c) = gen[((c - r) % columns + columns) % columns] == '+' ? 1.0 : -1.0;
  m.row(runs - 1).setConstant(-1.0);

  std::vector<std::string> names = factor_names;
  for (int c = k; c < columns; ++c) names.push_back("dummy_" + std::to_string(c - k + 1));
  Design d = make_design("plackett_burman", names, m,
                         std::vector<PointType>(runs, PointType::factorial));
  add_center_points(d, center_points);
  return d;
}

}  // namespace soilcal::doe
