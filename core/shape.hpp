#pragma once
/// Clump templates (rigid multisphere bodies) and the mass properties of their *union*: the
/// paper models soil agglomerates as spheres, ellipsoids and cones built from overlapping
/// spheres; mass, centre of mass and inertia come from the union volume, not the sum of spheres.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/quaternion.hpp"
#include "core/vec3.hpp"

namespace soilcal::core {

/// One sphere of a template, in the template's own frame.
struct SphereElement {
  Vec3 center_m{};
  double radius_m = 0.0;
};

/// A rigid body made of (possibly overlapping) spheres.
struct ClumpTemplate {
  std::string name;
  std::vector<SphereElement> spheres;
};

/// Mass properties of the union of a template's spheres per unit density.
struct MassProperties {
  double volume_m3 = 0.0;
  Vec3 center_m{};                       ///< centre of volume, template frame
  std::array<double, 3> principal_m5{};  ///< principal second moments / density (I / rho), ascending
  Quaternion principal_axes{};           ///< principal frame -> template frame
};

/// Voxel integration of the union on a grid of `resolution` cells along the longest side
/// (cell-centre sampling; the error falls as 1/resolution^2 for smooth shapes).
/// Throws std::invalid_argument for an empty template or a non-positive radius.
MassProperties union_mass_properties(const std::vector<SphereElement>& spheres, int resolution = 128);

/// One sphere.
ClumpTemplate sphere_template(double radius_m);

/// Ellipsoid with semi-axes a, b, c (along x, y, z). Rule: centres on a cubic grid inside the
/// ellipsoid whose spacing is chosen so that about `target_spheres` centres fall inside; each
/// sphere gets the radius of the largest sphere around its centre that fits inside the
/// ellipsoid (exact point-ellipsoid distance), spheres smaller than half a grid spacing are
/// dropped. The union approaches the ellipsoid as the count grows.
ClumpTemplate ellipsoid_template(double a_m, double b_m, double c_m, int target_spheres);

/// Cone of `height_m` and `base_radius_m`, base on z = 0, apex on +z. Rule: `spheres` centres
/// on the axis at z_k = height (k + 0.5) / (spheres + 1), k = 0..spheres-1, each with the radius
/// of the largest sphere that fits inside the cone there (touching the base or the side).
ClumpTemplate cone_template(double height_m, double base_radius_m, int spheres);

/// Distance from a point inside the ellipsoid (x/a)^2 + (y/b)^2 + (z/c)^2 <= 1 to its surface.
double distance_to_ellipsoid_surface_m(const Vec3& p, double a_m, double b_m, double c_m);

}  // namespace soilcal::core
