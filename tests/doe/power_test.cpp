// Power of two-level comparisons against published sample sizes.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "doe/power.hpp"

namespace soilcal::doe {
namespace {

// Smallest n per group of a two-sample t-test (two groups = a two-level design of 2n runs, df
// 2n - 2) that detects a standardised effect d.
int n_per_group(double d) {
  for (int n = 2; n < 10000; ++n)
    if (minimum_detectable_effect(1.0, 2 * n, 2 * n - 2) <= d) return n;
  return -1;
}

TEST(Power, ReproducesGPowerSampleSizes) {
  // G*Power 3, t tests - difference between two independent means, two tails, alpha 0.05,
  // power 0.80: d = 0.5 -> 64 per group, d = 0.8 -> 26, d = 1.0 -> 17.
  EXPECT_EQ(n_per_group(0.5), 64);
  EXPECT_EQ(n_per_group(0.8), 26);
  EXPECT_EQ(n_per_group(1.0), 17);
}

TEST(Power, EffectStandardErrorOfATwoLevelDesign) {
  EXPECT_DOUBLE_EQ(effect_standard_error(7.0, 12), 2 * 7.0 / std::sqrt(12.0));
}

TEST(Power, ReplicatesShrinkWithTheNoise) {
  // The arithmetic: a 2 deg effect at sigma 7 needs ~384 runs, at sigma 1 ~8 (the
  // z approximation); with t quantiles on a 12-run PB and 10 model terms slightly more, and at
  // sigma 1 one pass is not enough: 2 residual df put t_{0.975} at 4.30 (MDE 3.1 deg).
  const int noisy = replicates_for_effect(7.0, 12, 10, 2.0);
  const int quiet = replicates_for_effect(1.0, 12, 10, 2.0);
  EXPECT_GE(noisy * 12, 384);
  EXPECT_LE(noisy * 12, 420);
  EXPECT_EQ(quiet, 2);
  EXPECT_NEAR(minimum_detectable_effect(1.0, 12, 2), (4.302653 + 1.060660) * 2 / std::sqrt(12.0), 1e-5);
  EXPECT_LE(minimum_detectable_effect(7.0, noisy * 12, noisy * 12 - 10), 2.0);
  EXPECT_GT(minimum_detectable_effect(7.0, (noisy - 1) * 12, (noisy - 1) * 12 - 10), 2.0);
}

TEST(Power, ReplicatesForAStandardErrorOfTheMean) {
  EXPECT_EQ(replicates_for_standard_error(6.0, 1.0), 36);
  EXPECT_EQ(replicates_for_standard_error(0.1, 1.0), 2);
}

TEST(Power, RefusesMeaninglessInput) {
  EXPECT_THROW(minimum_detectable_effect(-1, 12, 5), std::invalid_argument);
  EXPECT_THROW(minimum_detectable_effect(1, 1, 5), std::invalid_argument);
  EXPECT_THROW(minimum_detectable_effect(1, 12, 0), std::invalid_argument);
  EXPECT_THROW(minimum_detectable_effect(1, 12, 5, 1.5), std::invalid_argument);
  EXPECT_THROW(replicates_for_effect(1, 12, 10, 0), std::invalid_argument);
}

}  // namespace
}  // namespace soilcal::doe
