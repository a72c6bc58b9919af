#pragma once
/// Comparison of two Mohr-Coulomb envelopes tau = c + sigma tan(phi): the measured direct shear
/// strengths against the simulated ones (Liu et al. 2023, Sec. 3.4, Fig. 16). The residual is decomposed
/// physically: a pooled regression with an indicator I (1 = measured, 0 = simulated),
///   tau = b0 + b1 sigma + b2 I + b3 I sigma,
/// tests the cohesion offset (b2, kPa) and the friction slope offset (b3, in tan phi) separately,
/// and both together (partial F of b2, b3). Every specimen and every simulated replicate is one
/// observation, so the measurement scatter and the simulation's seed scatter both enter the
/// residual mean square.

#include <string>
#include <vector>

namespace soilcal::doe {

/// One shear strength observation.
struct StrengthObservation {
  double normal_stress_kPa = 0;
  double shear_kPa = 0;
};

struct MohrCoulombEstimate {
  double cohesion_kPa = 0, cohesion_se_kPa = 0;
  double tan_phi = 0, tan_phi_se = 0;
  double friction_angle_deg = 0;
  double r2 = 0;
  int n = 0;
};

/// Least-squares envelope tau = c + sigma tan(phi) with standard errors: the one Mohr-Coulomb fit
/// (the validation here, `soilcal run shear` and its picture through service/json). Two
/// observations at two stresses give the line through them (standard errors NaN, R^2 = 1).
/// Throws std::invalid_argument with fewer than 2 observations or 2 distinct normal stresses.
MohrCoulombEstimate fit_envelope(const std::vector<StrengthObservation>& obs);

/// One normal stress level: measured mean +- sd (n) against the simulated mean +- sd (m).
struct LevelResidual {
  double normal_stress_kPa = 0;
  double measured_mean_kPa = 0, measured_sd_kPa = 0;
  int measured_n = 0;
  double simulated_mean_kPa = 0, simulated_sd_kPa = 0;
  int simulated_n = 0;
  double residual_kPa = 0;        ///< measured - simulated
  double standard_error_kPa = 0;  ///< of the residual
  double relative_error = 0;      ///< (simulated - measured) / measured
  double p = 1;                   ///< two-sided, t with the measured df (Welch when m > 1)
  bool significant = false;       ///< p below alpha / levels (Bonferroni)
};

struct EnvelopeComparison {
  MohrCoulombEstimate measured, simulated;
  double cohesion_offset_kPa = 0, cohesion_offset_se_kPa = 0, cohesion_offset_p = 1;
  double slope_offset = 0, slope_offset_se = 0, slope_offset_p = 1;  ///< in tan(phi)
  double joint_F = 0, joint_p = 1;                                   ///< H0: b2 = b3 = 0
  int df_residual = 0;
  std::vector<LevelResidual> levels;
  double rmse_kPa = 0;  ///< of the level residuals
  /// The RMSE a right model is expected to show on these replicates: the levels' standard errors,
  /// root-mean-squared (E[residual^2] = SE^2 for an unbiased mean). No model does better on average,
  /// so a ratio of RMSEs before / after is bounded by before / this.
  double rmse_floor_kPa = 0;
  double max_relative_error = 0;  ///< max |relative_error| over the levels
  bool significant = false;       ///< joint_p < alpha or any level significant
  double alpha = 0.05;
};

/// Compares the measured observations with the simulated ones (both at the same normal stress
/// levels; the levels are matched to 1e-6 kPa). Throws std::invalid_argument when a simulated
/// level has no measurement, or either side cannot be fitted.
EnvelopeComparison compare_envelopes(const std::vector<StrengthObservation>& measured,
                                     const std::vector<StrengthObservation>& simulated, double alpha = 0.05);

}  // namespace soilcal::doe
