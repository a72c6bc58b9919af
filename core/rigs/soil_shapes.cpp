#include "core/rigs/soil_shapes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/range_error.hpp"

namespace soilcal::core {
namespace {

// The layouts documented in soil_shapes.hpp (lengths in units of the largest sphere).
ClumpTemplate layout(SoilShape s) {
  switch (s) {
    case SoilShape::sphere: return {"sphere", {{{0, 0, 0}, 1.0}}};
    case SoilShape::ellipsoid: return {"ellipsoid", {{{-0.7, 0, 0}, 0.8}, {{0, 0, 0}, 1.0}, {{0.7, 0, 0}, 0.8}}};
    case SoilShape::cone:
      return {"cone", {{{0, 0, 0}, 1.0}, {{0.6, 0, 0}, 0.8}, {{1.1, 0, 0}, 0.6}, {{1.5, 0, 0}, 0.4}}};
  }
  return {};
}

SoilShapeInfo make_info(SoilShape s) {
  SoilShapeInfo info;
  const ClumpTemplate raw = layout(s);
  if (s == SoilShape::sphere) {  // exact: the rigs add spheres as spheres, not as clumps
    info.unit = raw;
    info.volume_m3 = 4.0 / 3.0 * std::numbers::pi;
    info.bounding_radius_m = info.min_sphere_radius_m = 1.0;
    return info;
  }
  const MassProperties m0 = union_mass_properties(raw.spheres);
  // scale the layout to the volume of the unit sphere and centre it on its centre of volume
  info.layout_scale = std::cbrt(4.0 / 3.0 * std::numbers::pi / m0.volume_m3);
  info.unit.name = raw.name;
  for (const SphereElement& e : raw.spheres)
    info.unit.spheres.push_back({info.layout_scale * (e.center_m - m0.center_m), info.layout_scale * e.radius_m});
  // the engine integrates exactly this template again (add_clump_template): same volume
  info.volume_m3 = union_mass_properties(info.unit.spheres).volume_m3;
  double lo = 1e300, hi = -1e300, width = 0.0;
  info.min_sphere_radius_m = 1e300;
  for (const SphereElement& e : info.unit.spheres) {
    info.bounding_radius_m = std::max(info.bounding_radius_m, norm(e.center_m) + e.radius_m);
    info.min_sphere_radius_m = std::min(info.min_sphere_radius_m, e.radius_m);
    lo = std::min(lo, e.center_m.x - e.radius_m);
    hi = std::max(hi, e.center_m.x + e.radius_m);
    width = std::max(width, 2.0 * e.radius_m);
  }
  info.aspect_ratio = (hi - lo) / width;
  return info;
}

}  // namespace

std::string_view soil_shape_name(SoilShape s) {
  switch (s) {
    case SoilShape::sphere: return "sphere";
    case SoilShape::ellipsoid: return "ellipsoid";
    case SoilShape::cone: return "cone";
  }
  return "?";
}

const SoilShapeInfo& soil_shape_info(SoilShape s) {
  static const std::array<SoilShapeInfo, 3> infos{make_info(SoilShape::sphere), make_info(SoilShape::ellipsoid),
                                                  make_info(SoilShape::cone)};
  return infos[static_cast<std::size_t>(s)];
}

double ShapeMix::max_bounding_factor() const {
  if (spheres_only()) return 1.0;  // exactly: keeps sphere packings bit for bit
  double b = 0.0;
  for (SoilShape s : all_soil_shapes)
    if (fraction(s) > 0.0) b = std::max(b, soil_shape_info(s).bounding_radius_m);
  return b;
}

double ShapeMix::min_sphere_factor() const {
  if (spheres_only()) return 1.0;
  double r = 1e300;
  for (SoilShape s : all_soil_shapes)
    if (fraction(s) > 0.0) r = std::min(r, soil_shape_info(s).min_sphere_radius_m);
  return r;
}

void ShapeMix::validate(const std::string& name) const {
  double sum = 0.0;
  for (SoilShape s : all_soil_shapes) {
    const double f = fraction(s);
    if (!(f >= 0.0 && f <= 1.0)) throw_out_of_range(name + "." + std::string(soil_shape_name(s)), f, "[0, 1]");
    sum += f;
  }
  if (!(std::abs(sum - 1.0) <= 1e-6))
    throw std::invalid_argument(name + " fractions sum to " + format_number(sum) + " (" + name + ".sphere + " + name +
                                ".ellipsoid + " + name + ".cone must be 1 within 1e-6)");
}

}  // namespace soilcal::core
