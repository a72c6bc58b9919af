#pragma once
/// The three soil agglomerate shapes of Liu et al. 2023, Sec. 2.4 (Fig. 3-4) as multisphere clump
/// templates, and a shape mix (fractions by number or by mass) for rain packings.
///
/// Every template is built at unit *equivalent-volume radius*: the union of its spheres has the
/// volume of a sphere of radius 1 m (4/3 pi m^3, by the voxel integration the engine uses,
/// `union_mass_properties`), with its centre of volume at the origin and its long axis along x.
/// A particle of size r from a SizeDistribution is this template scaled by r, so a clump and a
/// sphere of the same drawn size have the same volume and mass; a size distribution therefore
/// means the same thing (sieve or number fractions of equivalent-volume radii) for every shape.
///
/// Sphere layouts before the volume normalisation (the paper gives no dimensions; these are the
/// documented choices, aspect ratio = length / largest width):
///  - sphere:    1 sphere, radius 1.
///  - ellipsoid: 3 spheres on the x axis, radii 0.8, 1.0, 0.8 at x = -0.7, 0, 0.7: length 3.0,
///               width 2.0, aspect ratio 1.5 (a prolate, slightly waisted ellipsoid).
///  - cone:      4 spheres on the x axis of decreasing radius, 1.0, 0.8, 0.6, 0.4 at x = 0, 0.6,
///               1.1, 1.5: length 2.9, base width 2.0, aspect ratio 1.45, half-angle of the
///               tangent cone ~ 24 deg (a blunt cone with a rounded base).
/// After normalisation (`SoilShapeInfo::layout_scale` 0.894 ellipsoid, 0.933 cone) the smallest
/// sphere is 0.715 (ellipsoid) and 0.373 (cone) equivalent radii and the bounding radius 1.341
/// and 1.569: the rig time step follows the smallest sphere (Liu et al. 2023, Eq. 14), so a mix with cones
/// takes ~2.7x the steps of spheres, and the rain check (bounding spheres) needs a taller column.
/// The sphere is a plain sphere (exact volume and radius 1), never a one-sphere clump.

#include <array>
#include <string>
#include <string_view>

#include "core/shape.hpp"

namespace soilcal::core {

enum class SoilShape { sphere = 0, ellipsoid = 1, cone = 2 };
inline constexpr std::array<SoilShape, 3> all_soil_shapes{SoilShape::sphere, SoilShape::ellipsoid, SoilShape::cone};

/// "sphere", "ellipsoid", "cone".
std::string_view soil_shape_name(SoilShape s);

/// A soil shape at unit equivalent-volume radius (all lengths in units of that radius, m).
struct SoilShapeInfo {
  ClumpTemplate unit;                ///< spheres, centre of volume at the origin, long axis x
  double volume_m3 = 0.0;            ///< union volume (4/3 pi up to the voxel error, < 1e-3; sphere exact)
  double bounding_radius_m = 0.0;    ///< farthest sphere surface from the centre of volume
  double min_sphere_radius_m = 0.0;  ///< smallest sphere of the layout
  double aspect_ratio = 1.0;         ///< length along x / largest width
  double layout_scale = 1.0;         ///< factor applied to the layout above to normalise volume
};

/// The shape's unit template and its measures (computed once, thread-safe).
const SoilShapeInfo& soil_shape_info(SoilShape s);

/// Fractions of the three shapes in a packing, by number or by mass (`by_mass`). With sizes
/// as equivalent-volume radii a shape's mass does not depend on it, so both bases give the
/// same expected mix; they differ in what a packing honours exactly (see rain_pack).
struct ShapeMix {
  double sphere = 1.0;
  double ellipsoid = 0.0;
  double cone = 0.0;
  bool by_mass = false;

  /// Spheres only (the rigs' default).
  static ShapeMix spheres() { return {}; }
  /// Equal thirds by number: the paper says "most" agglomerates look like one of the three
  /// (Sec. 2.4) but gives no fractions; a third each is our assumption.
  static ShapeMix equal_thirds() { return {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0, false}; }

  [[nodiscard]] double fraction(SoilShape s) const {
    return s == SoilShape::sphere ? sphere : s == SoilShape::ellipsoid ? ellipsoid : cone;
  }
  [[nodiscard]] bool spheres_only() const { return ellipsoid == 0.0 && cone == 0.0; }
  /// Largest bounding radius / smallest sphere radius over the shapes in use (unit size).
  [[nodiscard]] double max_bounding_factor() const;
  [[nodiscard]] double min_sphere_factor() const;
  /// Each fraction in [0, 1], sum 1 within 1e-6; throws std::invalid_argument naming
  /// `<name>.sphere` etc. and the allowed range.
  void validate(const std::string& name) const;
};

}  // namespace soilcal::core
