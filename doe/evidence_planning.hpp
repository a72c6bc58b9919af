#pragma once
/// What more replicates would tell (issue 16, items 3-4): where two contending effects'
/// predictions differ most against the noise and how many specimens separate them, and whether
/// each candidate's signature is known well enough against the residual it must explain.
///
/// Separation. At their fitted values a and b predict the changes d_a,i and d_b,i. Their
/// difference is compared with the standard error it would be judged against today,
///   SE_i^2 = sd_m^2/n_m + sd_s^2/n_s + var(d_a,i) + var(d_b,i),
/// and, for the power calculation, with n specimens and n seeds per signature value:
///   SE_i(n) = sigma_i / sqrt(n),  sigma_i^2 = sd_m^2 + sd_s^2 + seeds_a var(d_a,i) + seeds_b var(d_b,i).
/// n is the smallest with minimum_detectable_effect(sigma_i, 4n, n - 1) <= |d_a,i - d_b,i|
/// (doe/power.hpp: 4n runs give its two-level SE 2 sigma / sqrt(4n) = sigma / sqrt(n); df of the
/// measured sample). Extra normal stresses of the shear test are interpolated linearly in the
/// normal stress between the measured levels (strength is close to linear in it, Mohr-Coulomb).

#include <string>
#include <vector>

#include "doe/residual_check.hpp"
#include "doe/signature_curve.hpp"

namespace soilcal::doe {

/// How well a candidate's signature is known against what it must explain (item 4).
struct SignaturePrecision {
  double worst_ratio = 0;  ///< max_i se(d_i) / max(|r_i|, residual SE_i) over the simulated values
  std::string worst_test;
  double worst_normal_stress_kPa = 0;
  bool too_noisy = false;  ///< worst_ratio > 1/3
  int seeds_needed = 0;    ///< seeds per value that bring the worst ratio to 1/3 (doe/power.hpp)
};

SignaturePrecision signature_precision(const std::vector<Observable>& observables, const SignatureCurve& curve);

struct SeparationPoint {
  std::string test;
  double normal_stress_kPa = 0;
  bool measured = true;             ///< false: an extra normal stress, interpolated
  double predicted_difference = 0;  ///< d_a - d_b at the fitted values
  double standard_error = 0;        ///< of that difference with today's replicates
  double z = 0;                     ///< |difference| / standard_error
  int replicates_for_power = 0;     ///< specimens, and seeds per signature value
  bool reachable = true;            ///< false: not even max_replicates reach the power
};

struct Separation {
  std::string a, b;                     ///< the two leading contenders
  std::vector<SeparationPoint> points;  ///< highest z first
};

struct SeparationOptions {
  double alpha = 0.05, power = 0.8;
  int max_replicates = 100;
  std::string shear_test = "direct_shear";        ///< the test extra normal stresses belong to
  std::vector<double> extra_normal_stresses_kPa;  ///< within its measured range
};

/// a, b: the contenders' curves and fitted values (on their axes). Throws std::invalid_argument
/// for an extra normal stress outside the measured range of options.shear_test (or when that
/// test has < 2 levels), or power/alpha outside (0, 1).
Separation separate(const std::vector<Observable>& observables, const std::string& name_a, const SignatureCurve& a,
                    double x_a, const std::string& name_b, const SignatureCurve& b, double x_b,
                    const SeparationOptions& options = {});

}  // namespace soilcal::doe
