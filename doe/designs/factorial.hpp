#pragma once
#include "doe/design.hpp"

namespace soilcal::doe {

/// Full 2^k factorial at coded -1/+1, standard (Yates) order: the first factor alternates fastest.
Design full_factorial_2level(const std::vector<std::string>& factor_names, int center_points = 0);

/// Full 3^k factorial at coded -1/0/+1, standard order.
Design full_factorial_3level(const std::vector<std::string>& factor_names);

}  // namespace soilcal::doe
