#include "doe/desirability.hpp"

#include <cmath>
#include <stdexcept>

namespace soilcal::doe {

double DesirabilityGoal::evaluate(double v) const {
  if (v < low || v > high) return 0.0;
  switch (goal) {
    case Goal::in_range: return 1.0;
    case Goal::maximize: return std::pow((v - low) / (high - low), weight_low);
    case Goal::minimize: return std::pow((high - v) / (high - low), weight_high);
    case Goal::target:
      if (v <= target) return target > low ? std::pow((v - low) / (target - low), weight_low) : 1.0;
      return high > target ? std::pow((high - v) / (high - target), weight_high) : 1.0;
  }
  return 0.0;
}

double overall_desirability(const std::vector<DesirabilityGoal>& goals, const std::vector<double>& values) {
  if (goals.size() != values.size()) throw std::invalid_argument("desirability: goals and values differ in count");
  double log_sum = 0, weight = 0;
  for (std::size_t i = 0; i < goals.size(); ++i) {
    const double d = goals[i].evaluate(values[i]);
    if (d <= 0) return 0.0;
    log_sum += goals[i].importance * std::log(d);
    weight += goals[i].importance;
  }
  return weight > 0 ? std::exp(log_sum / weight) : 1.0;
}

}  // namespace soilcal::doe
