#pragma once
/// Wall shapes and their closest point to a sphere centre. Walls are rigid, have a material
/// (soil-wall pair properties) and move with a prescribed velocity.

#include <algorithm>
#include <cmath>
#include <limits>
#include <variant>

#include "core/vec3.hpp"

namespace soilcal::core {

/// Infinite plane; particles live on the side `normal` points to (one-sided).
struct PlaneWall {
  Vec3 point_m{};        ///< a point of the plane
  Vec3 normal{0, 0, 1};  ///< unit normal towards the particles
};

/// Finite rectangle, two-sided, with edges: centre, unit normal, unit in-plane axis u (the
/// second axis is normal x u), half-lengths along u and along normal x u.
struct RectangleWall {
  Vec3 center_m{};
  Vec3 normal{0, 0, 1};
  Vec3 axis_u{1, 0, 0};
  double half_length_u_m = 0.0;
  double half_length_v_m = 0.0;
};

/// Inner surface of a finite cylinder (the angle-of-repose tube): particles live inside.
struct CylinderWall {
  Vec3 center_m{};     ///< centre of the axis segment
  Vec3 axis{0, 0, 1};  ///< unit axis
  double radius_m = 0.0;
  double half_length_m = 0.0;  ///< the surface spans centre +- half_length along the axis
};

using WallShape = std::variant<PlaneWall, RectangleWall, CylinderWall>;

/// Closest wall point to a sphere centre, as the contact law needs it.
struct WallPoint {
  double distance_m = 0.0;  ///< centre to wall surface along `normal` (< 0: centre behind a plane)
  Vec3 normal{};            ///< unit vector from the centre towards the wall
  bool valid = false;       ///< false when the geometry is degenerate (centre on an axis or edge)
};

inline WallPoint closest_point(const PlaneWall& w, const Vec3& x) {
  return {dot(x - w.point_m, w.normal), -w.normal, true};
}

inline WallPoint closest_point(const RectangleWall& w, const Vec3& x) {
  const Vec3 d = x - w.center_m;
  const Vec3 v_axis = cross(w.normal, w.axis_u);
  const double du = dot(d, w.axis_u), dv = dot(d, v_axis), dn = dot(d, w.normal);
  const double cu = std::clamp(du, -w.half_length_u_m, w.half_length_u_m);
  const double cv = std::clamp(dv, -w.half_length_v_m, w.half_length_v_m);
  if (cu == du && cv == dv) {  // over the face: plane contact on the particle's side
    return {std::abs(dn), dn >= 0.0 ? -w.normal : w.normal, dn != 0.0};
  }
  const Vec3 to_wall = (w.center_m + cu * w.axis_u + cv * v_axis) - x;  // to the edge
  const double dist = norm(to_wall);
  if (!(dist > 0.0)) return {};
  return {dist, to_wall * (1.0 / dist), true};
}

inline WallPoint closest_point(const CylinderWall& w, const Vec3& x) {
  const Vec3 d = x - w.center_m;
  const double da = dot(d, w.axis);
  const Vec3 rho = d - da * w.axis;
  const double r = norm(rho);
  if (!(r > 0.0)) return {};
  const Vec3 radial = rho * (1.0 / r);
  if (std::abs(da) <= w.half_length_m) return {w.radius_m - r, radial, true};
  // beyond an end: the closest point is on the rim circle
  const Vec3 rim = w.center_m + std::copysign(w.half_length_m, da) * w.axis + w.radius_m * radial;
  const Vec3 to_wall = rim - x;
  const double dist = norm(to_wall);
  if (!(dist > 0.0)) return {};
  return {dist, to_wall * (1.0 / dist), true};
}

/// Axis-aligned box holding every point of a wall (infinite where a plane is).
struct WallBounds {
  Vec3 lo_m{}, hi_m{};
};

inline WallBounds bounds(const PlaneWall& w) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  WallBounds b{{-inf, -inf, -inf}, {inf, inf, inf}};
  // an axis-aligned plane bounds that coordinate on the particles' side only: points behind it
  // are at a negative distance, i.e. always within reach
  const double n[3] = {w.normal.x, w.normal.y, w.normal.z};
  const double p[3] = {w.point_m.x, w.point_m.y, w.point_m.z};
  double* lo[3] = {&b.lo_m.x, &b.lo_m.y, &b.lo_m.z};
  double* hi[3] = {&b.hi_m.x, &b.hi_m.y, &b.hi_m.z};
  for (int k = 0; k < 3; ++k) {
    if (n[(k + 1) % 3] != 0.0 || n[(k + 2) % 3] != 0.0) continue;
    if (n[k] > 0.0) *hi[k] = p[k];
    else if (n[k] < 0.0) *lo[k] = p[k];
  }
  return b;
}

inline WallBounds bounds(const RectangleWall& w) {
  const Vec3 u = w.half_length_u_m * w.axis_u, v = w.half_length_v_m * cross(w.normal, w.axis_u);
  const Vec3 e{std::abs(u.x) + std::abs(v.x), std::abs(u.y) + std::abs(v.y), std::abs(u.z) + std::abs(v.z)};
  return {w.center_m - e, w.center_m + e};
}

inline WallBounds bounds(const CylinderWall& w) {
  const Vec3 a = w.half_length_m * w.axis;
  const Vec3 e{std::abs(a.x) + w.radius_m, std::abs(a.y) + w.radius_m, std::abs(a.z) + w.radius_m};
  return {w.center_m - e, w.center_m + e};
}

/// Moves a wall shape by `dx`.
inline void translate(WallShape& s, const Vec3& dx) {
  std::visit(
      [&](auto& w) {
        if constexpr (requires { w.point_m; }) w.point_m += dx;
        else w.center_m += dx;
      },
      s);
}

/// A reference point of the shape (torques are reported about it).
inline Vec3 reference_point(const WallShape& s) {
  return std::visit(
      [](const auto& w) {
        if constexpr (requires { w.point_m; }) return w.point_m;
        else return w.center_m;
      },
      s);
}

}  // namespace soilcal::core
