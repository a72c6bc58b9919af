// The residual check's size when the simulation has fewer seeds than the measurement has
// specimens (doe/residual_check.hpp, simulated_seeds_for). Issue 16: on the standard preset a
// nothing-hidden soil read an AoR residual at p = 0.0026 from 10 specimens against 3 seeds whose
// sd came out a sixth of the specimens'.
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gtest/gtest.h>

#include <memory>
#include <utility>
#include <vector>

#include "doe/residual_check.hpp"

namespace {
using namespace soilcal::doe;

std::vector<double> draw(gsl_rng* rng, int n, double mean = 31.0) {
  std::vector<double> x(static_cast<std::size_t>(n));
  for (double& v : x) v = mean + gsl_ran_gaussian(rng, 1.3);
  return x;
}

// How often Welch's t rejects a true null at alpha: specimens and seeds from one distribution.
double rejection_rate(int specimens, int seeds, double alpha, unsigned long seed) {
  std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> rng(gsl_rng_alloc(gsl_rng_mt19937), &gsl_rng_free);
  gsl_rng_set(rng.get(), seed);
  const int trials = 20000;
  int rejected = 0;
  for (int k = 0; k < trials; ++k) {
    const Observable o{"aor", 0, summarise(draw(rng.get(), specimens)), summarise(draw(rng.get(), seeds))};
    rejected += residual_t_test(o).p < alpha;
  }
  return static_cast<double>(rejected) / trials;
}

TEST(ResidualCheck, SeedsSizedByTheSpecimensKeepWelchsSize) {
  const int seeds = simulated_seeds_for(10, 3, 20);
  EXPECT_EQ(seeds, 5);
  // 20,000 trials: the rate's standard error at 0.01 is 0.0007.
  const double sized = rejection_rate(10, seeds, 0.01, 1);
  EXPECT_GT(sized, 0.0075);
  EXPECT_LT(sized, 0.0135);
  // The seeds the ds stage ran before: twice the nominal rate.
  EXPECT_GT(rejection_rate(10, 3, 0.01, 2), 0.016);
}

TEST(ResidualCheck, SeedsForFewSpecimensStayAtTheSpecsFloorAndCap) {
  EXPECT_EQ(simulated_seeds_for(3, 3, 20), 3);
  EXPECT_EQ(simulated_seeds_for(0, 2, 20), 2);
  EXPECT_EQ(simulated_seeds_for(11, 2, 20), 6);
  EXPECT_EQ(simulated_seeds_for(100, 3, 20), 20);
  EXPECT_EQ(simulated_seeds_for(10, 8, 4), 8);  // a cap below the floor keeps the floor
}

Observable aor_of(const std::vector<double>& specimens, const std::vector<double>& seeds) {
  return {"aor", 0, summarise(specimens), summarise(seeds)};
}

TEST(ResidualCheck, TheMarginIsTheNearestThresholdCrossed) {
  // A wrong AoR and an envelope that agrees: the AoR test decides, against alpha / 2.
  const std::vector<Observable> obs{{"aor", 0, {33.0, 1.0, 10}, {30.0, 1.0, 5}},
                                    {"direct_shear", 100, {60.0, 4.0, 3}, {60.5, 4.0, 3}}};
  const ResidualCheck check = check_residual(obs, 0.05);
  ASSERT_TRUE(check.significant);
  EXPECT_NEAR(significance_margin(check), check.tests[0].p / 0.025, 1e-12);
  EXPECT_LT(significance_margin(check), kRecheckMargin);  // p ~ 1e-4: taken as it is
  const std::vector<Observable> agree{{"aor", 0, {31.0, 1.0, 10}, {30.8, 1.0, 5}}};
  EXPECT_GE(significance_margin(check_residual(agree, 0.05)), 1.0);
}

// The ds stage's two rounds on one AoR observable: 10 specimens against 5 seeds, and when the
// residual is significant near its threshold (margin >= kRecheckMargin) 5 fresh seeds more, the
// verdict taken on all 10. Returns the rejection rate of (one round, two rounds).
std::pair<double, double> recheck_rates(double simulated_mean, unsigned long seed) {
  std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> rng(gsl_rng_alloc(gsl_rng_mt19937), &gsl_rng_free);
  gsl_rng_set(rng.get(), seed);
  const int trials = 20000;
  int one = 0, two = 0;
  for (int k = 0; k < trials; ++k) {
    const std::vector<double> specimens = draw(rng.get(), 10);
    std::vector<double> seeds = draw(rng.get(), 5, simulated_mean);
    const ResidualCheck first = check_residual({aor_of(specimens, seeds)}, 0.05);
    one += first.significant;
    if (!first.significant) continue;
    if (significance_margin(first) < kRecheckMargin) {
      ++two;
      continue;
    }
    for (double v : draw(rng.get(), 5, simulated_mean)) seeds.push_back(v);
    two += check_residual({aor_of(specimens, seeds)}, 0.05).significant;
  }
  return {static_cast<double>(one) / trials, static_cast<double>(two) / trials};
}

TEST(ResidualCheck, ARecheckOnMoreSeedsKeepsThePowerAndHalvesTheFalseAlarms) {
  // Nothing to find: the two-round rule rejects less than half as often as one round (measured
  // 0.051 -> 0.022; the standard error of a rate at 0.05 is 0.0015).
  const auto [null_one, null_two] = recheck_rates(31.0, 3);
  EXPECT_GT(null_one, 0.04);
  EXPECT_LT(null_two, 0.6 * null_one);
  // A model 2 deg (1.5 sd) off: the second round keeps nearly all of the first's power (measured
  // 0.679 -> 0.667; at 1.5 deg 0.467 -> 0.433).
  const auto [off_one, off_two] = recheck_rates(29.0, 4);
  EXPECT_GT(off_one, 0.6);
  EXPECT_GT(off_two, 0.95 * off_one);
}

}  // namespace
