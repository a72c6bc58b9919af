// Agreement within a tolerance (doe/agreement.hpp, issue 16): not significant is not agreement.
#include <gsl/gsl_cdf.h>
#include <gtest/gtest.h>

#include <random>

#include "doe/agreement.hpp"

namespace {
using namespace soilcal::doe;

Observable aor(double measured_mean, double measured_sd, int n, double simulated_mean, double simulated_sd, int ns) {
  return {"aor", 0, {measured_mean, measured_sd, n}, {simulated_mean, simulated_sd, ns}};
}

TEST(Agreement, TheIntervalIsTheOneSidedTQuantileOfTheResidual) {
  // one simulated seed: the one-sample t with the measured df (n - 1 = 10)
  const ResidualCheck c = check_residual({aor(45, std::sqrt(11.0), 11, 44, 0, 1)});
  const AgreementCheck a = check_agreement(c, {3.0});
  const double t = gsl_cdf_tdist_Qinv(0.05, 10);  // 1.812
  ASSERT_EQ(a.observables.size(), 1u);
  EXPECT_NEAR(a.observables[0].standard_error, 1.0, 1e-12);
  EXPECT_NEAR(a.observables[0].low, 1 - t, 1e-9);
  EXPECT_NEAR(a.observables[0].high, 1 + t, 1e-9);
  EXPECT_TRUE(a.observables[0].within);  // 2.81 < 3
  EXPECT_EQ(a.verdict, Agreement::agrees);
  EXPECT_NEAR(a.observables[0].standard_error_needed, 2.0 / t, 1e-9);
  EXPECT_EQ(check_agreement(c, {2.5}).verdict, Agreement::undetermined);  // 2.81 > 2.5
}

TEST(Agreement, ALargeResidualTheCheckCannotSeeIsUndeterminedNeverAgreement) {
  // a 30 deg error on three noisy specimens: p > 0.05, yet nowhere near +- 3 deg
  const ResidualCheck c = check_residual({aor(75, 25, 3, 45, 8, 3)});
  ASSERT_FALSE(c.significant) << c.observables[0].p;
  const AgreementCheck a = check_agreement(c, {3.0});
  EXPECT_EQ(a.verdict, Agreement::undetermined);
  EXPECT_EQ(a.observables[0].standard_error_needed, 0.0);  // the residual itself is beyond it
}

TEST(Agreement, AFailedTestFailsAndTheOthersAreJudgedOnTheirOwn) {
  const std::vector<Observable> obs{aor(60, 1, 5, 44, 1, 5),
                                    {"direct_shear", 50, {40, 1, 3, 5}, {40.2, 1, 3, 5}},
                                    {"direct_shear", 100, {70, 1, 3, 5}, {69.5, 1, 3, 5}}};
  const ResidualCheck c = check_residual(obs);
  ASSERT_EQ(c.failed_tests, std::vector<std::string>{"aor"});
  const AgreementCheck a = check_agreement(c, {3.0, 6.0, 10.5});
  EXPECT_EQ(a.verdict, Agreement::fails);
  ASSERT_EQ(a.tests.size(), 2u);
  EXPECT_EQ(a.tests[0].verdict, Agreement::fails);
  EXPECT_EQ(a.tests[1].verdict, Agreement::agrees);
  // one level too wide for its tolerance leaves its test undetermined
  EXPECT_EQ(check_agreement(c, {3.0, 0.5, 10.5}).tests[1].verdict, Agreement::undetermined);
}

TEST(Agreement, BadTolerancesAreNamed) {
  const ResidualCheck c = check_residual({aor(45, 2, 3, 44, 1, 3)});
  EXPECT_THROW(check_agreement(c, {}), std::invalid_argument);
  try {
    check_agreement(c, {0.0});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tolerances[0]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(check_agreement(c, {std::nan("")}), std::invalid_argument);
}

// The test's size: with the true residual at the tolerance, agreement is claimed at most ~alpha of
// the time (TOST is conservative with Welch's df), and with no true residual and enough data it
// is claimed most of the time.
double agreement_rate(double true_residual, int n, int ns, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 2.0);
  int agreed = 0;
  const int trials = 4000;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> m(n), s(ns);
    for (double& x : m) x = 44 + true_residual + noise(rng);
    for (double& x : s) x = 44 + noise(rng);
    const Observable o{"aor", 0, summarise(m), summarise(s)};
    agreed += check_agreement(check_residual({o}), {3.0}).verdict == Agreement::agrees;
  }
  return static_cast<double>(agreed) / trials;
}

TEST(Agreement, ClaimsAgreementAtTheToleranceAtMostAlphaOfTheTime) {
  EXPECT_LT(agreement_rate(3.0, 5, 6, 1), 0.05 + 0.01);
  EXPECT_LT(agreement_rate(-3.0, 3, 3, 2), 0.05 + 0.01);
  EXPECT_GT(agreement_rate(0.0, 10, 10, 3), 0.8);
}

}  // namespace
