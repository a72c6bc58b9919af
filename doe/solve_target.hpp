#pragma once
/// Factor settings whose predicted response equals a target (Liu et al. 2023, Eq. 9: AoR = 44.32 deg).
/// The target is a level surface of the fitted model, so several distinct points are returned.

#include <cstdint>
#include <optional>
#include <vector>

#include "doe/desirability.hpp"
#include "doe/least_squares.hpp"

#include "doe/choices.hpp"

namespace soilcal::doe {

struct SolveTargetOptions {
  int starts = 40;  ///< multi-start points (the centre, then seeded uniform points in the box)
  std::uint64_t seed = 1;
  Preference preference = Preference::nearest_center;
  /// Per-factor goals for Preference::desirability (empty = every factor in range).
  std::vector<DesirabilityGoal> factor_goals;
  /// Response goal for Preference::desirability (default: target-is-best on the fitted range).
  std::optional<DesirabilityGoal> response_goal;
  double min_separation_coded = 0.2;  ///< solutions closer than this (max-norm) are one solution
  int max_solutions = 8;
  double confidence = 0.95;  ///< of the prediction interval
  double tolerance = 1e-6;   ///< |predicted - target| accepted as on target
};

struct TargetSolution {
  Eigen::VectorXd coded;
  double predicted = 0, pi_low = 0, pi_high = 0;
  double distance_to_center = 0;  ///< Euclidean, coded units
  double desirability = 1;
};

struct TargetSolveResult {
  std::vector<TargetSolution> solutions;        ///< ranked best first; empty when not reachable
  double predicted_min = 0, predicted_max = 0;  ///< the model's range over the bounds
  bool reachable = false;
};

/// Solves predict(x) = target for x in [lower, upper] (coded units) with NLopt's SLSQP from many
/// starts: each start is projected onto the level surface (nearest point), and the distinct
/// results are ranked by the declared preference. Throws std::invalid_argument on bad bounds.
TargetSolveResult solve_for_target(const Fit& fit, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                   double target, const SolveTargetOptions& options = {});

}  // namespace soilcal::doe
