// The residual check's size when the simulation has fewer seeds than the measurement has
// specimens (doe/residual_check.hpp, simulated_seeds_for). Issue 16: on the standard preset a
// nothing-hidden soil read an AoR residual at p = 0.0026 from 10 specimens against 3 seeds whose
// sd came out a sixth of the specimens'.
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "doe/residual_check.hpp"

namespace {
using namespace soilcal::doe;

std::vector<double> draw(gsl_rng* rng, int n) {
  std::vector<double> x(static_cast<std::size_t>(n));
  for (double& v : x) v = 31.0 + gsl_ran_gaussian(rng, 1.3);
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

}  // namespace
