#pragma once
/// A servo-controlled wall on top of the public World API: between steps it reads the wall's
/// force and sets its velocity (World::set_wall_velocity), as PFC's and LIGGGHTS' servo walls do.

#include <algorithm>

#include "core/world.hpp"

namespace soilcal::core {

/// Proportional servo along a unit axis: the wall moves along `axis` (towards the particles)
/// while the particles' push on it, measured along -axis, is below the target, and back when
/// above:  v = clamp(gain (F_target - F), -max_speed, max_speed) axis.
struct ServoWall {
  WallId wall = 0;
  Vec3 axis{0, 0, -1};           ///< unit direction of travel that compresses the sample
  double target_force_N = 0.0;   ///< wanted push of the particles on the wall
  double gain_m_s_per_N = 0.0;   ///< proportional gain
  double max_speed_m_s = 0.05;   ///< speed limit
  Vec3 extra_velocity_m_s{};     ///< added to the servo velocity (e.g. a rigid-body motion)

  /// The push of the particles on the wall against the compression axis, N.
  [[nodiscard]] double measured_force_N(const World& w) const { return -dot(w.wall_force_N(wall), axis); }
  /// Reads the force and sets the wall's velocity for the next step; returns the speed set.
  double update(World& w) const {
    const double v = std::clamp(gain_m_s_per_N * (target_force_N - measured_force_N(w)), -max_speed_m_s, max_speed_m_s);
    w.set_wall_velocity(wall, v * axis + extra_velocity_m_s);
    return v;
  }
};

}  // namespace soilcal::core
