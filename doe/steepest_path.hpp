#pragma once
/// Path of steepest ascent or descent from a first-order fit toward a target response
/// (Box & Wilson 1951; Myers, Montgomery & Anderson-Cook, Response Surface Methodology, Ch. 5).

#include <optional>
#include <string>
#include <vector>

#include "doe/factor.hpp"
#include "doe/least_squares.hpp"

#include "doe/choices.hpp"

namespace soilcal::doe {

struct SteepestPathOptions {
  double step_coded = 0.5;  ///< coded units per step (see StepRule)
  int steps = 5;            ///< path points including the start
  StepRule rule = StepRule::proportional;
  std::vector<std::string> moving;  ///< factors that move; empty = every factor with a main effect
  std::optional<Eigen::VectorXd> start_coded;  ///< default: the design centre
  /// Allowed natural range per factor (same order as the factors); default: [low, high].
  std::vector<std::pair<double, double>> allowed_natural;
};

struct PathPoint {
  int step = 0;
  Eigen::VectorXd coded, natural;
  double predicted = 0;  ///< the first-order model's prediction (an extrapolation off the design)
  bool clipped = false;  ///< some factor is held at its allowed bound
};

struct SteepestPath {
  int direction = +1;              ///< +1 ascent (target above the start), -1 descent
  Eigen::VectorXd gradient_coded;  ///< main-effect coefficients of the moving factors (0 for others)
  std::vector<PathPoint> points;
  std::optional<int> target_step;  ///< first step whose prediction reaches the target
};

/// Throws std::invalid_argument when the fit lacks a main effect for a moving factor, all moving
/// coefficients are zero, or an option is out of range (named in the message).
SteepestPath steepest_path(const Fit& first_order, const std::vector<Factor>& factors, double target,
                           const SteepestPathOptions& options = {});

}  // namespace soilcal::doe
