#include "doe/power.hpp"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace soilcal::doe {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("power: " + what);
}

}  // namespace

double effect_standard_error(double sigma, int runs) {
  require(sigma >= 0 && std::isfinite(sigma), "sigma must be finite and >= 0");
  require(runs >= 2, "a two-level effect needs >= 2 runs");
  return 2.0 * sigma / std::sqrt(static_cast<double>(runs));
}

double minimum_detectable_effect(double sigma, int runs, double df, double alpha, double power) {
  require(df >= 1, "df must be >= 1");
  require(alpha > 0 && alpha < 1, "alpha must be in (0, 1)");
  require(power > 0 && power < 1, "power must be in (0, 1)");
  const double t_alpha = gsl_cdf_tdist_Pinv(1.0 - alpha / 2.0, df);
  const double t_power = gsl_cdf_tdist_Pinv(power, df);
  return (t_alpha + t_power) * effect_standard_error(sigma, runs);
}

int replicates_for_effect(double sigma, int base_runs, int model_terms, double delta, double alpha, double power,
                          int max_replicates) {
  require(delta > 0, "the effect to detect must be > 0");
  require(base_runs >= 2 && model_terms >= 1, "needs >= 2 runs and >= 1 model term");
  for (int r = 1; r < max_replicates; ++r) {
    const int n = r * base_runs;
    if (n - model_terms < 1) continue;  // no residual degrees of freedom yet
    if (minimum_detectable_effect(sigma, n, n - model_terms, alpha, power) <= delta) return r;
  }
  return max_replicates;
}

int replicates_for_standard_error(double sd, double standard_error, int max_replicates) {
  require(sd >= 0 && std::isfinite(sd), "sd must be finite and >= 0");
  require(standard_error > 0, "the standard error must be > 0");
  const double n = std::ceil((sd / standard_error) * (sd / standard_error));
  return static_cast<int>(std::clamp(n, 2.0, static_cast<double>(max_replicates)));
}

}  // namespace soilcal::doe
