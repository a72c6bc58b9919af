#pragma once
/// Derringer-Suich desirability (Derringer & Suich 1980, J. Qual. Technol. 12:214).

#include <vector>

namespace soilcal::doe {

enum class Goal { in_range, minimize, maximize, target };

/// Desirability of one quantity on [low, high]: 1 at the goal, 0 outside the range, with shape
/// weights (weight < 1 is lenient, > 1 strict) and an importance in the overall mean.
struct DesirabilityGoal {
  Goal goal = Goal::in_range;
  double low = 0, high = 1;
  double target = 0;  ///< for Goal::target
  double weight_low = 1, weight_high = 1;
  double importance = 1;

  double evaluate(double value) const;
};

/// Overall desirability: the importance-weighted geometric mean of the individual ones.
double overall_desirability(const std::vector<DesirabilityGoal>& goals, const std::vector<double>& values);

}  // namespace soilcal::doe
