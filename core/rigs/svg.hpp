#pragma once
/// Pictures of rig results as SVG text (the caller writes the file; rigs do no I/O).

#include <string>
#include <vector>

#include "core/rigs/aor_rig.hpp"
#include "core/rigs/heap_measure.hpp"
#include "core/rigs/shear_rig.hpp"
#include "core/rigs/tillage_rig.hpp"

namespace soilcal::core {

/// Side view of a heap (particles projected on the x-z plane) with the fitted left and right
/// silhouette flank lines and their angles, and one panel of the sector profiles with their
/// flank fits; the title gives the sector mean, sd and the silhouette angle.
std::string heap_svg(const std::vector<Vec3>& centers_m, const std::vector<double>& radii_m, const HeapMeasurement& m,
                     const std::string& title = "");
/// heap_svg of a finished AoR run.
std::string aor_svg(const AorResult& r);

/// A fitted Mohr-Coulomb line tau = c + sigma tan(phi), to draw (the fit is the caller's).
struct EnvelopeLine {
  double cohesion_Pa = 0.0;
  double friction_angle_deg = 0.0;
  double r2 = 0.0;
};

/// Shear stress against displacement (one curve per normal stress) and the tau-sigma plane with
/// the peak and residual points and their Mohr-Coulomb lines (c, phi, R^2).
std::string shear_svg(const ShearSeriesResult& r, const EnvelopeLine& peak, const EnvelopeLine& residual);

/// Draft, vertical and lateral force on the tool against travel (the stationary means as
/// dashed lines) and the furrow cross-section before and after the pull.
std::string tillage_svg(const TillageResult& r);

}  // namespace soilcal::core
