#pragma once
/// Tracing a validation residual to the effect the model lacks (issue 6, step 3-4).
///
/// Each candidate effect is a model change with one parameter (bond strength, surface energy,
/// a friction coefficient, the shear modulus). Its *signature* is simulated: the direct shear
/// strengths at every normal stress and the AoR at a few values of the parameter, the base value
/// among them, all with the base run's seed (common random numbers: the differences are not
/// buried in seed scatter). The residual r_j = measured - simulated(base) at each normal stress is
/// then fitted by each signature alone, the parameter bounded by the values simulated and the AoR
/// kept within the measured sd:
///   min_v  sum_j ((r_j - dtau_j(v)) / se_j)^2   s.t.  |AoR_base + dAoR(v) - AoR_target| <= sd,
/// with dtau_j, dAoR piecewise linear in v (or log v) between the simulated values. The fraction
/// of the weighted residual sum of squares a candidate removes is its evidence; the candidate
/// that explains the most, and at least `min_explained_fraction`, is chosen.
///
/// Recalibration of the chosen effect: a small one-factor design around its value, a quadratic
/// per normal stress and for the AoR (a line while it would leave no residual degree of freedom)
/// fitted by least squares, and NLopt minimising the joint misfit of both tests on the fitted
/// curves under the AoR constraint; each error counts the measured mean's variance (the AoR's
/// sd^2 / n) plus the curve's prediction variance (sigma^2 x0'(X'X)^-1 x0, sigma^2 the seeds' own
/// scatter when the design has it), the constraint keeps
/// the AoR curve within the measured sd plus 2 of its standard errors, and when no value meets
/// it, it is dropped. The value's interval is the profile of that misfit (below).

#include <string>
#include <vector>

namespace soilcal::doe {

struct EffectSignature {
  std::string name;                            ///< e.g. "bonds", "sliding_friction"
  std::string parameter;                       ///< the parameter varied (paper_tables.json name)
  bool log_scale = false;                      ///< interpolate in log(value); all values > 0 then
  std::vector<double> values;                  ///< ascending, the base value among them
  std::size_t base_index = 0;                  ///< which entry of `values` is the base model
  std::vector<std::vector<double>> shear_kPa;  ///< [value][level] simulated strength
  std::vector<double> aor_deg;                 ///< [value] simulated AoR
};

struct ResidualTarget {
  std::vector<double> normal_stress_kPa;
  std::vector<double> residual_kPa;           ///< measured mean - simulated base, per level
  std::vector<double> standard_error_kPa;     ///< per level, > 0
  double aor_base_deg = 0;                    ///< simulated AoR of the base model
  double aor_target_deg = 0, aor_sd_deg = 0;  ///< measured AoR mean and sd
};

struct CandidateExplanation {
  std::string name, parameter;
  double value = 0;  ///< best value within the simulated range and the AoR limit
  double base_value = 0;
  double explained_fraction = 0;  ///< 1 - weighted SS after / before (0: nothing, 1: all)
  double rmse_before_kPa = 0, rmse_after_kPa = 0;
  double aor_predicted_deg = 0;
  bool aor_within_sd = true;               ///< the constraint could be met
  std::vector<double> residual_after_kPa;  ///< per level
};

struct Attribution {
  std::vector<CandidateExplanation> candidates;  ///< best explanation first
  int chosen = -1;                               ///< index into `candidates`, -1 when none explains enough
  std::string reason;                            ///< one line for people
};

/// Throws std::invalid_argument naming the signature and field when sizes disagree, values are
/// not ascending, the base index is out of range, or a log-scale value is not positive.
Attribution attribute_residual(const ResidualTarget& target, const std::vector<EffectSignature>& signatures,
                               double min_explained_fraction = 0.5);

/// The variance of one design point (a seed mean) and its degrees of freedom (0: unknown).
struct PointVariance {
  double var = 0;
  double df = 0;
};
/// Pure error: the replicates' scatter about their own point's mean, pooled over the points,
/// divided by the replicates per point (the mean count), so the variance of one point's mean.
/// Groups with fewer than 2 replicates add nothing; none with 2 gives df 0. Throws
/// std::invalid_argument for a replicate that is not finite (summarise).
PointVariance pooled_point_variance(const std::vector<std::vector<double>>& replicates_per_point);

/// The joint recalibration of one effect parameter.
struct EffectDesign {
  std::string parameter;
  bool log_scale = false;
  std::vector<double> values;                  ///< >= 3 distinct values
  std::vector<std::vector<double>> shear_kPa;  ///< [value][level]
  std::vector<double> aor_deg;                 ///< [value]
  /// The points' seed scatter (pure error), per level and for the AoR; a missing or df-0 entry
  /// leaves that curve its own residual.
  std::vector<PointVariance> shear_point_variance;
  PointVariance aor_point_variance;
};
struct EffectMeasurement {
  std::vector<double> shear_mean_kPa, shear_se_kPa;  ///< per level
  double aor_mean_deg = 0, aor_sd_deg = 0;
  std::size_t aor_replicates = 1;  ///< behind the AoR mean: its variance is sd^2 / n
};
/// Where the misfit rises by chi2_1(level) above its minimum, the rise scaled by the dispersion
/// max(1, misfit / df) when the tests disagree beyond their noise (quasi-likelihood: McCullagh &
/// Nelder, Generalized Linear Models, 2nd ed. 1989, ch. 9), within the AoR constraint when it
/// holds. An open end reaches the design's edge: the data may allow values beyond it.
struct ValueInterval {
  double low = 0, high = 0;  ///< natural units of the parameter
  double level = 0.95;
  bool open_low = false, open_high = false;
  double dispersion = 1;
};
struct EffectSolution {
  double value = 0;
  ValueInterval value_interval;
  std::vector<double> predicted_shear_kPa;  ///< per level, on the fitted curves
  double predicted_aor_deg = 0;
  double misfit = 0;    ///< sum of squared standardised errors (shear levels + AoR)
  int misfit_df = 0;    ///< levels + 1 terms less the parameter
  double misfit_p = 1;  ///< chi2(misfit_df) tail: small when the two tests disagree at any value
  bool aor_within_sd = true;
  bool at_bound = false;  ///< the optimum lies on the edge of the design: extend it
};
/// Throws std::invalid_argument naming the field for sizes that disagree, errors that are not
/// > 0, or an interval level outside (0, 1).
EffectSolution solve_effect(const EffectDesign& design, const EffectMeasurement& measured,
                            double interval_level = 0.95);

}  // namespace soilcal::doe
