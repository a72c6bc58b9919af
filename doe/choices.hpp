#pragma once
/// The method choices a campaign spec names (no Eigen here: the service's headers include this
/// beside cpp-httplib, whose <resolv.h> defines a `_res` macro that breaks Eigen's headers).

namespace soilcal::doe {

/// How the steepest path steps (steepest_path.hpp).
enum class StepRule {
  proportional,  ///< classic: each factor moves step * b_j / max|b|, the largest effect by `step`
  sign_only,     ///< each factor moves `step` coded units in the sign of b_j (Liu et al. 2023, Table 3)
};

/// How the solutions on the target surface are ranked (solve_target.hpp).
enum class Preference {
  nearest_center,  ///< rank by distance to the design centre (least extrapolation, smallest PI)
  desirability,    ///< rank by Derringer-Suich desirability of the factor goals and the response
};

}  // namespace soilcal::doe
