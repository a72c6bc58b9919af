#pragma once
/// Static angle of repose of a heap of spheres, measured as a person measuring a photo would.
///
/// Surface profile: around the vertical axis through (center_x, center_y), the heap is cut into
/// N azimuthal sectors and each sector into radial bins of width `bin_width_m`; in each bin the
/// profile point is the topmost particle surface (r of its centre, z + radius - base). The
/// silhouette of a side view (along y, then along x) is built the same way over all particles,
/// with |x| (or |y|) as the radius: left and right flanks of two orthogonal views.
///
/// Flank rule (documented choice): with H the heap height (highest particle top above the
/// base) and H_p the highest point of one profile (sector or silhouette side), the flank is the
/// run of profile points (ordered by r) from the outermost point higher than `top_fraction` H_p
/// to the first point after it lower than `toe_fraction` H, both included (they lie on a cone's
/// flank line; a standing column, whose flank drops within one bin, keeps two points). Above top_fraction H the apex is
/// rounded (or, for cohesive soil, a plateau); below toe_fraction H single particles roll out and form the toe. A line
/// h = a + b r is fitted to the flank by least squares and the angle is atan(-b). Defaults 0.2 and 0.8: the middle 60 %
/// of the height.
///
/// Estimators that average over the whole heap (issue 14; the sector fits of the highest
/// particles are noisy on lumpy cohesive heaps). The line fits use the flank rule above on
/// profiles that average more:
///  - `flanks`: the heap's height map (the top of the union of spheres, seen from above, on a
///    grid of half a bin; gaps between spheres filled from their neighbours) is cut into
///    `flank_azimuths` wedges; in each wedge and radial bin the profile point is the mean height
///    of the covered cells. Angle: mean over the wedges. (A fixed band of the heap height H
///    instead of the rule takes in the plateau of a flat-topped cohesive heap, whose mean
///    height is below 0.8 H: 18 deg against 35-47 on the quick preset.)
///  - `views`: the outline of the heap as photographed from the side (the top of the union of
///    sphere discs, projected on a vertical plane, on bins of half a bin width) in
///    `silhouette_views` directions over 180 deg, two flanks each (lethe's GranuHeap averages
///    16 silhouettes over 180 deg). Angle: mean over the flanks.
///  - `envelope`: the volume V and centroid height z_c of the height map above the toe height
///    z0 = toe_fraction H. A cone cut at z0 leaves a cone of the same angle, for which z_c = h/4
///    and V = pi R^2 h / 3, so tan(angle) = h / R = sqrt(64 pi z_c^3 / (3 V)). No packing
///    fraction, no apex, no toe.
///  - `centroid`: the same from the particles' mass above z0 (MercuryDPM's heap calibration
///    uses atan(4 z_COM / R_base)): z_c = h/4 and, about the vertical axis through the centre of
///    mass, <r^2> = 3 R^2 / 10 for a solid cone, so tan(angle) = 4 z_c / sqrt(10 <r^2> / 3).
///    Assumes a uniform packing fraction through the heap.

#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include "core/vec3.hpp"

namespace soilcal::core {

struct HeapMeasureSpec {
  int sectors = 8;          ///< azimuthal sectors, [1, 360]
  double center_x_m = 0.0;  ///< heap axis
  double center_y_m = 0.0;
  double base_z_m = 0.0;      ///< base plate surface
  double bin_width_m = 0.0;   ///< radial bin width; 0 = the mean particle radius
  double toe_fraction = 0.2;  ///< flank starts above this fraction of H, [0, top_fraction)
  double top_fraction = 0.8;  ///< flank ends below this fraction of H, (toe_fraction, 1]
  int min_points = 2;         ///< fewer flank points: the sector has no angle, [2, inf)
  int flank_azimuths = 16;    ///< wedges of the `flanks` estimator, [1, 360]
  int silhouette_views = 8;   ///< side views of the `views` estimator over 180 deg, [1, 180]
  /// Throws std::invalid_argument naming the field and the allowed range.
  void validate() const;
};

/// One profile point: radius from the axis (or |x| in a side view) and surface height.
struct ProfilePoint {
  double r_m = 0.0;
  double h_m = 0.0;
  bool on_flank = false;  ///< used by the fit
};

/// The fit of one flank (a sector, or one side of a silhouette).
struct FlankFit {
  std::vector<ProfilePoint> profile;  ///< ordered by r
  std::optional<double> angle_deg;    ///< atan(-slope); none if too few flank points
  double slope = 0.0;                 ///< dh/dr
  double intercept_m = 0.0;           ///< h at r = 0
  double r2 = 0.0;                    ///< coefficient of determination of the fit
  int points = 0;                     ///< flank points used
};

struct HeapMeasurement {
  std::vector<FlankFit> sector_fits;               ///< one per sector, sector k centred at (k + 0.5) 360/N deg
  std::vector<std::optional<double>> sectors_deg;  ///< per-sector angles (none: no fit)
  double aor_deg = 0.0;                            ///< mean of the sector angles
  double aor_sd_deg = 0.0;                         ///< their sample standard deviation (0 with one sector)
  int valid_sectors = 0;
  /// Silhouette flanks of two orthogonal side views: -x, +x (view along y), -y, +y (along x).
  std::vector<FlankFit> silhouette_fits;
  double silhouette_deg = 0.0;  ///< mean of the valid silhouette flank angles
  double silhouette_sd_deg = 0.0;
  double heap_height_m = 0.0;  ///< highest particle top above the base
  double base_radius_m = 0.0;  ///< mean over sectors of the fitted line's foot (h = 0)
  double bin_width_m = 0.0;    ///< the bin width used
  /// Whole-heap estimators (see the top of this file).
  std::vector<FlankFit> azimuth_fits;  ///< `flanks`: wedge k centred at (k + 0.5) 360/N deg
  double flank_deg = 0.0;              ///< mean of the valid wedge angles
  double flank_sd_deg = 0.0;
  int valid_flanks = 0;
  std::vector<FlankFit> view_fits;  ///< `views`: view k (axis at k 180/M deg), 2k: negative side, 2k+1: positive
  double views_deg = 0.0;           ///< mean of the valid outline flank angles
  double views_sd_deg = 0.0;
  int valid_views = 0;
  std::optional<double> envelope_deg;  ///< none: no height-map volume above the toe height
  double envelope_volume_m3 = 0.0;     ///< height map above z0 = toe_fraction H
  double envelope_centroid_m = 0.0;    ///< its centroid height above z0
  std::optional<double> centroid_deg;  ///< none: no particle above the toe height
};

/// The heap's angle estimators, in the order of `all_heap_estimators`.
enum class HeapEstimator { sectors, silhouette, flanks, views, envelope, centroid };
inline constexpr std::array<HeapEstimator, 6> all_heap_estimators{HeapEstimator::sectors,  HeapEstimator::silhouette,
                                                                  HeapEstimator::flanks,   HeapEstimator::views,
                                                                  HeapEstimator::envelope, HeapEstimator::centroid};
/// "sectors", "silhouette", "flanks", "views", "envelope", "centroid".
std::string_view heap_estimator_name(HeapEstimator e);
/// The inverse; throws std::invalid_argument naming the allowed values.
HeapEstimator heap_estimator_from_name(std::string_view name);

/// One estimator's reading of a heap: the angle, the spread of its parts within the heap (sd of
/// the sector, wedge or flank angles; 0 for the whole-heap estimators) and the parts' angles.
struct HeapEstimate {
  HeapEstimator estimator = HeapEstimator::sectors;
  std::optional<double> deg;  ///< none: the heap gave this estimator nothing to fit
  double spread_deg = 0.0;
  int count = 0;  ///< valid parts (1 for a whole-heap estimate)
  std::vector<std::optional<double>> parts_deg;
};
std::vector<HeapEstimate> heap_estimates(const HeapMeasurement& m);

/// Measures a heap; `radii_m` parallel to `centers_m`. Throws std::invalid_argument for a bad
/// spec or mismatched inputs; a heap with no valid sector gives valid_sectors == 0.
HeapMeasurement measure_heap(const std::vector<Vec3>& centers_m, const std::vector<double>& radii_m,
                             const HeapMeasureSpec& spec);

}  // namespace soilcal::core
