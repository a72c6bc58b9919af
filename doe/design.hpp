#pragma once
/// A design: a table of runs in coded units with point types and a run order.

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "doe/factor.hpp"

namespace soilcal::doe {

/// What a run is for, as Design-Expert and rsm label them.
enum class PointType { factorial, axial, edge, center };
const char* to_string(PointType t);

struct Design {
  std::string kind;                       ///< "plackett_burman", "box_behnken", ...
  std::vector<std::string> factor_names;  ///< one per column; PB dummies are named "dummy_N"
  Eigen::MatrixXd coded;                  ///< runs x factors, coded units, standard order
  std::vector<PointType> point_types;     ///< one per run
  std::vector<int> run_order;             ///< run_order[i] = position (1-based) of run i

  int runs() const { return static_cast<int>(coded.rows()); }
  int factors() const { return static_cast<int>(coded.cols()); }
};

/// Builds a Design from rows in standard order (run order = standard order).
Design make_design(std::string kind, std::vector<std::string> factor_names, Eigen::MatrixXd coded,
                   std::vector<PointType> point_types);

/// Appends `n` centre points (all factors at 0).
void add_center_points(Design& design, int n);

/// Randomises the run order with a Fisher-Yates shuffle driven by mt19937_64(seed): the same
/// seed gives the same order on every platform (std::shuffle's algorithm is not specified).
void randomize_run_order(Design& design, std::uint64_t seed);

/// Natural-unit matrix of the design (runs x factors); `factors` must match the design's columns
/// by count (dummy columns are passed through in coded units when `factors` is shorter).
Eigen::MatrixXd to_natural(const Design& design, const std::vector<Factor>& factors);

/// CSV with columns std_order, run_order, point_type, then each factor (coded), and, when
/// `factors` is given, each factor's natural value as "<name>_natural".
std::string to_csv(const Design& design, const std::vector<Factor>& factors = {});

}  // namespace soilcal::doe
