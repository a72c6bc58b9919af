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
/// flank line; a standing column, whose flank drops within one bin, keeps two points). Above top_fraction H the apex is rounded (or, for cohesive soil, a plateau);
/// below toe_fraction H single particles roll out and form the toe. A line h = a + b r is fitted
/// to the flank by least squares and the angle is atan(-b). Defaults 0.2 and 0.8: the middle
/// 60 % of the height.

#include <optional>
#include <vector>

#include "core/vec3.hpp"

namespace soilcal::core {

struct HeapMeasureSpec {
  int sectors = 8;                ///< azimuthal sectors, [1, 360]
  double center_x_m = 0.0;        ///< heap axis
  double center_y_m = 0.0;
  double base_z_m = 0.0;          ///< base plate surface
  double bin_width_m = 0.0;       ///< radial bin width; 0 = the mean particle radius
  double toe_fraction = 0.2;      ///< flank starts above this fraction of H, [0, top_fraction)
  double top_fraction = 0.8;      ///< flank ends below this fraction of H, (toe_fraction, 1]
  int min_points = 2;             ///< fewer flank points: the sector has no angle, [2, inf)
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
  std::vector<FlankFit> sector_fits;             ///< one per sector, sector k centred at (k + 0.5) 360/N deg
  std::vector<std::optional<double>> sectors_deg;  ///< per-sector angles (none: no fit)
  double aor_deg = 0.0;        ///< mean of the sector angles
  double aor_sd_deg = 0.0;     ///< their sample standard deviation (0 with one sector)
  int valid_sectors = 0;
  /// Silhouette flanks of two orthogonal side views: -x, +x (view along y), -y, +y (along x).
  std::vector<FlankFit> silhouette_fits;
  double silhouette_deg = 0.0;     ///< mean of the valid silhouette flank angles
  double silhouette_sd_deg = 0.0;
  double heap_height_m = 0.0;      ///< highest particle top above the base
  double base_radius_m = 0.0;      ///< mean over sectors of the fitted line's foot (h = 0)
  double bin_width_m = 0.0;        ///< the bin width used
};

/// Measures a heap; `radii_m` parallel to `centers_m`. Throws std::invalid_argument for a bad
/// spec or mismatched inputs; a heap with no valid sector gives valid_sectors == 0.
HeapMeasurement measure_heap(const std::vector<Vec3>& centers_m, const std::vector<double>& radii_m,
                             const HeapMeasureSpec& spec);

}  // namespace soilcal::core
