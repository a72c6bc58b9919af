#pragma once
#include "doe/design.hpp"

namespace soilcal::doe {

/// Plackett-Burman screening design (Plackett & Burman 1946) with `runs` in {8, 12, 16, 20, 24}
/// for `factor_names.size()` <= runs - 1 factors. Rows 1..N-1 are cyclic right-shifts of the
/// published generator row, row N is all -1. Columns not assigned to a factor are kept as
/// "dummy_1", "dummy_2", ... so that their sum of squares estimates error.
/// Throws std::invalid_argument naming the allowed values when runs or factor count is wrong.
Design plackett_burman(const std::vector<std::string>& factor_names, int runs, int center_points = 0);

}  // namespace soilcal::doe
