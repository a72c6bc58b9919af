#pragma once
#include "doe/design.hpp"

namespace soilcal::doe {

enum class CcdAlpha { face_centered, rotatable };

/// Central composite design: a 2^k factorial, 2k axial points at +/-alpha and centre points.
/// alpha = 1 (face-centred, stays inside the factor ranges) or (2^k)^(1/4) (rotatable).
Design central_composite(const std::vector<std::string>& factor_names, CcdAlpha alpha,
                         int center_points = 6);

/// The axial distance used for `alpha` with k factors.
double ccd_alpha(int factors, CcdAlpha alpha);

}  // namespace soilcal::doe
