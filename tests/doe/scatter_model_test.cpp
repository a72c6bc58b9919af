// The direct shear test's scatter as one model of its normal stresses, and the residual check's
// size with it (doe/scatter_model.hpp, issue 16). The rig's seed scatter grows with the stress:
// 1.8 / 3.1 / 11.1 / 10.4 kPa at 50 / 100 / 200 / 300 kPa (standard preset, 8 seeds,
// docs/EVIDENCE.md); a constant sd pooled over the levels understated it at 300 kPa, where a
// nothing-hidden soil then read a residual at p = 1.3e-4.
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "doe/residual_check.hpp"
#include "doe/scatter_model.hpp"

namespace {
using namespace soilcal::doe;

using Rng = std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)>;
Rng make_rng(unsigned long seed) {
  Rng rng(gsl_rng_alloc(gsl_rng_mt19937), &gsl_rng_free);
  gsl_rng_set(rng.get(), seed);
  return rng;
}

const std::vector<double> kStrength_kPa{26.6, 51.1, 101.4, 143.8};  // the rig's means at 50-300 kPa

// The scatter truths a model must cope with: the rig's (proportional), a constant one, and a mix.
enum class Truth { proportional, constant, mixed };
double truth_sd(Truth t, double mean) {
  switch (t) {
    case Truth::proportional: return 0.075 * mean;
    case Truth::constant: return 4.0;
    case Truth::mixed: return std::hypot(3.0, 0.05 * mean);
  }
  return 0;
}

SampleSummary sample(gsl_rng* rng, double mean, double sd, int n, double noise = 0) {
  std::vector<double> x(static_cast<std::size_t>(n));
  for (double& v : x) v = mean + gsl_ran_gaussian(rng, sd) + (noise > 0 ? gsl_ran_gaussian(rng, noise) : 0.0);
  return summarise(x);
}

TEST(ScatterModel, RecoversAConstantAndAProportionalScatter) {
  Rng rng = make_rng(3);
  for (Truth t : {Truth::constant, Truth::proportional}) {
    std::vector<SampleSummary> levels;
    for (double m : kStrength_kPa) levels.push_back(sample(rng.get(), m, truth_sd(t, m), 400));
    const ScatterModel model = fit_scatter(levels);
    EXPECT_EQ(model.df, 4 * 399 - 1);
    for (double m : kStrength_kPa) EXPECT_NEAR(model.sd_at(m), truth_sd(t, m), 0.08 * truth_sd(t, m)) << m;
  }
}

TEST(ScatterModel, OneLevelIsItsOwnSdAndNoScatterIsZero) {
  const ScatterModel one = fit_scatter({{10.0, 2.0, 3}, {20.0, 5.0, 1}});
  EXPECT_DOUBLE_EQ(one.sd_at(10.0), 2.0);
  EXPECT_EQ(one.df, 2);
  const ScatterModel none = fit_scatter({{10.0, 0.0, 3}, {20.0, 0.0, 3}});
  EXPECT_EQ(none.sd_at(20.0), 0.0);
  EXPECT_THROW(fit_scatter({{10.0, 1.0, 1}}), std::invalid_argument);
}

// How often the shear test of a right model fails at alpha: 4 normal stresses, 3 specimens (a
// seed plus 1.5 kPa of measurement noise, as `soilcal synth` makes them) against 2 seeds; the
// scatter either shared by one model (`share_scatter`) or, as before, one constant sd pooled
// over the levels and their chi2s summed.
double shear_rejection_rate(Truth truth, bool model, double alpha, unsigned long seed) {
  Rng rng = make_rng(seed);
  const int trials = 10000;
  int rejected = 0;
  for (int k = 0; k < trials; ++k) {
    std::vector<Observable> obs;
    for (double m : kStrength_kPa)
      obs.push_back({"direct_shear", m, sample(rng.get(), m, truth_sd(truth, m), 3, 1.5),
                     sample(rng.get(), m, truth_sd(truth, m), 2)});
    if (model) share_scatter(obs, "direct_shear");
    else
      for (SampleSummary Observable::*side : {&Observable::measured, &Observable::simulated}) {
        double ss = 0, df = 0;
        for (const auto& o : obs) ss += (o.*side).sd * (o.*side).sd * ((o.*side).n - 1), df += (o.*side).n - 1;
        for (auto& o : obs) (o.*side).sd = std::sqrt(ss / df), (o.*side).df = static_cast<int>(df);
      }
    rejected += check_residual(obs, alpha).tests.front().p < alpha;
  }
  return static_cast<double>(rejected) / trials;
}

TEST(ScatterModel, TheSharedScatterKeepsTheShearTestsSizeWhereAConstantPoolDoesNot) {
  const double alpha = 0.025;  // the shear test's threshold beside the AoR (alpha / 2 tests)
  for (Truth t : {Truth::proportional, Truth::constant, Truth::mixed}) {
    const unsigned long seed = 11 + static_cast<unsigned long>(t);
    const double shared = shear_rejection_rate(t, true, alpha, seed),
                 pooled = shear_rejection_rate(t, false, alpha, seed);
    std::printf("truth %d: the shared model rejects %.4f, the constant pool %.4f (alpha %.3f)\n", static_cast<int>(t),
                shared, pooled, alpha);
    // The ML shape costs a little size with 1-2 df per level (1.0-1.5x at 10,000 trials).
    EXPECT_LT(shared, 1.75 * alpha) << static_cast<int>(t);
    EXPECT_GT(shared, 0.6 * alpha) << static_cast<int>(t);
    // On the rig's scatter the constant pool raises twice the false alarms.
    if (t == Truth::proportional) {
      EXPECT_GT(pooled, 1.6 * shared);
    }
  }
}

TEST(ScatterModel, AnFTestReplacesTheChi2SumOnlyWhereTheScatterIsShared) {
  std::vector<Observable> obs;
  for (double m : kStrength_kPa) obs.push_back({"direct_shear", m, {m + 2.0, 0.08 * m, 3}, {m, 0.07 * m, 2}});
  obs.push_back({"aor", 0, {31.0, 1.0, 10}, {30.5, 1.2, 5}});
  const ResidualCheck own = check_residual(obs);
  EXPECT_EQ(own.tests[0].F_df, 0.0);
  share_scatter(obs, "direct_shear");
  EXPECT_TRUE(obs[0].measured.shared && obs[3].simulated.shared && !obs[4].measured.shared);
  const ResidualCheck shared = check_residual(obs);
  EXPECT_GT(shared.tests[0].F_df, 0.0);
  EXPECT_EQ(shared.tests[1].F_df, 0.0);  // one level: its t, as before
  EXPECT_NEAR(shared.joint_chi2, shared.tests[0].chi2 + shared.tests[1].chi2, 1e-12);
}

}  // namespace
