#pragma once
/// The scatter of one measured test across its levels (direct shear at its normal stresses), as
/// one model fitted to all of them: each level's sd alone has 1-3 df, too few to test on.
///
/// The model is the two-component error model (Rocke & Lorenzato, Technometrics 37(2) 1995):
///   var(level) = sd0^2 + (cv * mean)^2,
/// a part that does not grow with the strength (a measurement's noise, a specimen's cohesion) and
/// one that does (its friction: a shear strength's seed scatter grows with the normal stress,
/// 1.8 / 3.1 / 11 / 10 kPa at 50-300 kPa on the standard rig, docs/EVIDENCE.md). Fitted by
/// maximum likelihood to the levels' sample variances, (n - 1) s^2 / var ~ chi2(n - 1). A
/// constant sd pooled over levels whose scatter grows with the stress understates it at the high
/// levels and made the shear test ~2.3x liberal (tests/doe/scatter_model_test.cpp).

#include <string>
#include <vector>

#include "doe/residual_check.hpp"

namespace soilcal::doe {

struct ScatterModel {
  double sd0 = 0;  ///< the constant part, in the levels' unit
  double cv = 0;   ///< the part proportional to the level's mean (a coefficient of variation)
  int df = 0;      ///< degrees of freedom of the fitted scale: sum of (n - 1), less 1 for the shape
  /// The model's sd at a level of this mean.
  double sd_at(double mean) const;
};

/// Fits the model to the levels (each with n >= 2; a level with n < 2 carries no scatter and is
/// skipped). With one level the model is that level's sd (df n - 1). All sds 0: a model of 0.
/// Throws std::invalid_argument if no level has n >= 2, or a mean or sd is not finite.
ScatterModel fit_scatter(const std::vector<SampleSummary>& levels);

/// Gives the observables of `test` one scatter model per side (measured, simulated): each level
/// with n >= 2 takes the model's sd at its mean and the model's df, marked `shared` (so
/// check_residual tests them by one F test). A side with fewer than 2 such levels keeps its sds.
void share_scatter(std::vector<Observable>& observables, const std::string& test);

}  // namespace soilcal::doe
