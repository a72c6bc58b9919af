#pragma once
#include <optional>

#include "doe/design.hpp"

namespace soilcal::doe {

/// Default centre points of a Box-Behnken design: 5 for 3 or 4 factors (the paper's 17-run
/// design for k = 3), 6 for 5 to 7 factors (Design-Expert's defaults).
int box_behnken_default_center_points(int factors);

/// Box-Behnken design (Box & Behnken 1960) for 3 to 7 factors. k = 3, 4, 5: a 2^2 factorial on
/// every pair of factors, the others at 0 (12, 24, 40 edge runs). k = 6 and 7: Box and Behnken's
/// incomplete blocks of three factors, a 2^3 factorial on each (48 and 56 edge runs).
Design box_behnken(const std::vector<std::string>& factor_names,
                   std::optional<int> center_points = std::nullopt);

}  // namespace soilcal::doe
