#pragma once
/// The history step shared by the tangential spring (mindlin_tangential.hpp) and the rolling
/// spring (rolling_epsd.hpp): between steps the contact normal turns, so the stored vector is
/// projected onto the current tangent plane and rescaled to its old length (a rotation for a
/// small turn, as LIGGGHTS and EDEM do it), so no spring energy appears or vanishes by the turn.

#include <cmath>

#include "core/vec3.hpp"

namespace soilcal::core {

/// `v` rotated into the plane normal to the unit vector n, keeping its length (unchanged if v is
/// zero or parallel to n).
[[gnu::always_inline]] inline Vec3 rotate_into_tangent_plane(Vec3 v, const Vec3& n) {
  const double old2 = norm_squared(v);
  if (old2 > 0.0) {
    v -= dot(v, n) * n;
    const double new2 = norm_squared(v);
    if (new2 > 0.0) v *= std::sqrt(old2 / new2);
  }
  return v;
}

}  // namespace soilcal::core
