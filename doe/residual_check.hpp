#pragma once
/// Is the calibrated set's residual significant on every measured test (issue 16, item 1)?
///
/// An *observable* is one number a measured test yields: the AoR, or the direct shear strength at
/// one normal stress. For each, the measured specimens (mean, sd, n) are compared with the
/// calibrated set's simulated seeds (mean, sd, n) by Welch's t (one simulated seed: the t of the
/// measured mean against a fixed value, df = n - 1). So that levels with few specimens (small df,
/// heavy-tailed t) combine correctly, each two-sided p is mapped to the chi-square(1) quantile
/// with the same tail, q = F^-1_{chi2,1}(1 - p), which is exactly chi2(1) under H0; a test's
/// statistic is the sum over its levels (chi2 with `levels` df). That sum needs independent
/// levels: where a test's scatter is one model fitted over its levels (`SampleSummary::shared`,
/// doe/scatter_model.hpp) every level's t shares the same estimate, the ts are dependent and
/// their sum was liberal (1.4x at equal sds). Such a test is one F test instead,
///   F = (1 / L) sum_j r_j^2 / V_j ~ F(L, nu),
/// V_j the residual's variance at level j and nu the Satterthwaite df of the summed variance
/// (each side's variance one chi2 estimate); its p is mapped to the chi2(L) quantile with the
/// same tail. The joint statistic is the sum over the tests. A test fails when its p < alpha / tests (Bonferroni over
/// tests), so a wrong AoR is a failure however many direct shear levels agree; the residual is significant when any
/// test fails or the joint p < alpha.

#include <string>
#include <vector>

#include "doe/hypothesis_tests.hpp"

namespace soilcal::doe {

/// A sample's summary statistics, in the observable's unit (deg for the AoR, kPa for shear).
struct SampleSummary {
  double mean = 0, sd = 0;
  int n = 0;
  int df = 0;  ///< degrees of freedom of sd; 0: n - 1 (an sd pooled over the levels of a test has more)
  /// sd comes from one scatter model of the test's levels (doe/scatter_model.hpp), so the levels'
  /// sds are one estimate, not independent ones.
  bool shared = false;
};
/// The degrees of freedom of a summary's sd.
inline double sd_df(const SampleSummary& s) { return s.df > 0 ? s.df : s.n - 1.0; }

/// Mean, sample sd (n - 1; 0 for one value) and n of replicate values (GSL). Throws
/// std::invalid_argument for an empty list or a value that is not finite.
SampleSummary summarise(const std::vector<double>& replicates);

/// One observable: the measured specimens and the calibrated set's simulated seeds.
struct Observable {
  std::string test;              ///< "aor", "direct_shear", ... (observables of one test share it)
  double normal_stress_kPa = 0;  ///< the level within the test; 0 for a one-level test (AoR)
  SampleSummary measured;        ///< n >= 2, sd > 0
  SampleSummary simulated;       ///< n >= 1; sd used when n >= 2
};

struct ObservableResidual {
  std::string test;
  double normal_stress_kPa = 0;
  double residual = 0;        ///< measured - simulated mean
  double standard_error = 0;  ///< sqrt(sd_m^2/n_m + sd_s^2/n_s)
  double t = 0, df = 0, p = 1;
  double chi2 = 0;           ///< p mapped to a chi2(1) quantile
  bool significant = false;  ///< p < alpha / observables
};

struct TestResidual {
  std::string test;
  int levels = 0;
  double chi2 = 0, p = 1;    ///< chi2(levels): the levels' sum, or the F test's p as its quantile
  double F = 0, F_df = 0;    ///< the F test of a shared scatter, F(levels, F_df); F_df 0: none
  bool significant = false;  ///< p < alpha / tests
};

struct ResidualCheck {
  std::vector<ObservableResidual> observables;  ///< input order
  std::vector<TestResidual> tests;              ///< first-appearance order
  double joint_chi2 = 0, joint_p = 1;
  int joint_df = 0;
  bool significant = false;
  std::vector<std::string> failed_tests;  ///< tests that fail; the lowest-p one if only joint_p does
  double alpha = 0.05;
};

/// Throws std::invalid_argument naming the observable and field for an empty list, an empty test
/// name, measured n < 2 or sd <= 0, simulated n < 1 or sd < 0, or alpha outside (0, 1).
ResidualCheck check_residual(const std::vector<Observable>& observables, double alpha = 0.05);

/// Throws std::invalid_argument as check_residual does, for one observable (index i).
void check_observable(const Observable& o, std::size_t i);

/// Measured against simulated: Welch's t (two-sided p, Welch-Satterthwaite df from each sd's
/// sd_df) when the simulation has >= 2 seeds, else the one-sample t of the measured mean with the
/// measured sd's df.
TTestResult residual_t_test(const Observable& o);

/// Variance of the residual's mean: sd_m^2/n_m (+ sd_s^2/n_s when the simulation has >= 2 seeds).
double residual_variance(const Observable& o);

/// Seeds the simulated side of an observable needs so that Welch's t keeps its size against
/// `measured_n` specimens: ceil(measured_n / 2), within [at_least, at_most]. With far fewer seeds
/// than specimens the seeds' sd (few df) dominates the residual's variance and the
/// Welch-Satterthwaite df overstates its precision: the test is liberal (Monte Carlo, equal sd,
/// tests/doe/residual_check_test.cpp: 10 specimens against 3 seeds reject at 1.5x alpha = 0.025
/// and ~3x alpha = 0.0026; against 5 seeds within 1.25x).
int simulated_seeds_for(int measured_n, int at_least, int at_most);

/// How near its threshold a significant residual is: the smallest p / threshold over what made it
/// significant (a failing test's p against alpha / tests, the joint p against alpha); >= 1 when
/// the residual is not significant.
double significance_margin(const ResidualCheck& check);

/// A significant residual whose margin is at least this is re-checked on more seeds before the
/// loop acts on it (the ds stage's second round, ds_2), and is significant only if it still is on
/// all the seeds; one below it is taken as it is. The rule "reject when p1 < m t, or when
/// m t <= p1 < t and p on the extended seeds < t" rejects at most where the one-round test
/// does (each rejection needs p1 < t), so it keeps the test's size; it spends seeds only on a
/// residual a seed draw could have made (Monte Carlo in tests/doe/residual_check_test.cpp).
inline constexpr double kRecheckMargin = 0.1;

}  // namespace soilcal::doe
