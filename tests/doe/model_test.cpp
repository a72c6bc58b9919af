#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "doe/anova.hpp"
#include "doe/backward_elimination.hpp"
#include "doe/csv_table.hpp"
#include "doe/designs/box_behnken.hpp"
#include "paper_tables.hpp"

namespace soilcal::doe {
namespace {

TEST(Terms, NamesParseAndHierarchy) {
  const std::vector<std::string> f{"A", "B", "mu_s"};
  const Term t = parse_term("A^2*mu_s", f);
  EXPECT_EQ(t.exponents, (std::vector<int>{2, 0, 1}));
  EXPECT_EQ(t.name(f), "A^2*mu_s");
  EXPECT_EQ(t.order(), 3);
  EXPECT_TRUE(t.contains(parse_term("A*mu_s", f)));
  EXPECT_TRUE(t.contains(parse_term("A^2", f)));
  EXPECT_FALSE(t.contains(parse_term("B", f)));
  EXPECT_FALSE(t.contains(t));
  EXPECT_NEAR(t.evaluate(Eigen::Vector3d(2, 5, 3)), 12.0, 1e-15);
  EXPECT_NEAR(t.derivative(Eigen::Vector3d(2, 5, 3), 0), 12.0, 1e-15);  // 2 A mu_s
  EXPECT_THROW(parse_term("Q*A", f), std::invalid_argument);
  EXPECT_THROW(parse_term("A^x", f), std::invalid_argument);

  const auto quad = model_terms("quadratic", {"D", "E", "I"});
  std::vector<std::string> got;
  for (const auto& q : quad) got.push_back(q.name({"D", "E", "I"}));
  EXPECT_EQ(got, (std::vector<std::string>{"intercept", "D", "E", "I", "D*E", "D*I", "E*I", "D^2", "E^2", "I^2"}));
  EXPECT_EQ(model_terms("cubic", {"A", "B", "C"}).size(), 20u);
  EXPECT_EQ(model_terms("2fi", {"A", "B", "C"}).size(), 7u);
  EXPECT_EQ(model_terms("pure_quadratic", {"A", "B", "C"}).size(), 7u);
  EXPECT_EQ(model_terms("A+B+A*B+A^2*B", {"A", "B"}).size(), 5u);
  EXPECT_THROW(model_terms("A+A", {"A", "B"}), std::invalid_argument);
}

TEST(LeastSquares, SimpleRegressionMatchesClosedForm) {
  // y = a + b x: se(b) = s / sqrt(Sxx), se(a) = s sqrt(1/n + xbar^2/Sxx).
  Dataset d{{"x"}, Eigen::MatrixXd(6, 1), Eigen::VectorXd(6)};
  d.x << 1, 2, 3, 4, 5, 6;
  d.y << 2.1, 3.9, 6.2, 7.8, 10.1, 12.2;
  const Fit f = fit_least_squares(d, model_terms("linear", {"x"}));
  const double xbar = 3.5, sxx = 17.5;
  double sxy = 0;
  for (int i = 0; i < 6; ++i) sxy += (d.x(i, 0) - xbar) * (d.y(i) - d.y.mean());
  const double b = sxy / sxx, a = d.y.mean() - b * xbar;
  EXPECT_NEAR(f.beta(1), b, 1e-12);
  EXPECT_NEAR(f.beta(0), a, 1e-12);
  const double s = std::sqrt(f.rss / 4);
  EXPECT_NEAR(f.coefficients[1].std_error, s / std::sqrt(sxx), 1e-12);
  EXPECT_NEAR(f.coefficients[0].std_error, s * std::sqrt(1.0 / 6 + xbar * xbar / sxx), 1e-12);
  // 95% CI with t(0.975, 4) = 2.776445
  EXPECT_NEAR(f.coefficients[1].ci95_high - f.coefficients[1].estimate, 2.776445 * s / std::sqrt(sxx), 1e-5);
  EXPECT_NEAR(f.leverage.sum(), 2.0, 1e-12);
}

TEST(LeastSquares, AliasedTermsAreNamedAndDropped) {
  Dataset d{{"A", "B"}, Eigen::MatrixXd(5, 2), Eigen::VectorXd(5)};
  d.x << -1, -2, 0, 0, 1, 2, 0.5, 1, -0.5, -1;  // B = 2A
  d.y << 1, 2, 3, 2.6, 1.4;
  const Fit f = fit_least_squares(d, model_terms("linear", d.factor_names));
  EXPECT_EQ(f.aliased_terms, (std::vector<std::string>{"B"}));
  EXPECT_EQ(f.parameters(), 2);
  // A Box-Behnken design cannot estimate A^3 (it equals A at levels -1, 0, 1).
  const Design bb = box_behnken({"A", "B", "C"});
  Dataset c{{"A", "B", "C"}, bb.coded, Eigen::VectorXd::LinSpaced(17, 0, 1)};
  const Fit cubic = fit_least_squares(c, model_terms("cubic", c.factor_names));
  EXPECT_NE(std::find(cubic.aliased_terms.begin(), cubic.aliased_terms.end(), "A^3"), cubic.aliased_terms.end());
}

TEST(LeastSquares, TooFewRunsIsAnErrorNamingBothCounts) {
  Dataset d{{"A", "B"}, Eigen::MatrixXd::Random(4, 2), Eigen::VectorXd::Random(4)};
  try {
    fit_least_squares(d, model_terms("quadratic", d.factor_names));
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("4 runs"), std::string::npos) << e.what();
  }
}

TEST(Anova, PredictedR2AdequatePrecisionOnThePapersBoxBehnken) {
  const Dataset d = test::paper_dataset("bb_runs");
  const Anova a = anova(d, fit_least_squares(d, model_terms("quadratic", d.factor_names)));
  // PRESS by brute-force leave-one-out refits agrees with the leverage formula.
  double press = 0;
  for (int i = 0; i < 17; ++i) {
    Dataset loo{d.factor_names, Eigen::MatrixXd(16, 3), Eigen::VectorXd(16)};
    for (int r = 0, o = 0; r < 17; ++r)
      if (r != i) loo.x.row(o) = d.x.row(r), loo.y(o++) = d.y(r);
    const Fit f = fit_least_squares(loo, model_terms("quadratic", d.factor_names));
    press += std::pow(d.y(i) - f.predict(d.x.row(i).transpose()), 2);
  }
  ASSERT_TRUE(a.press.has_value());
  EXPECT_NEAR(*a.press, press, 1e-9);
  EXPECT_NEAR(*a.pred_r2, 1 - press / a.total.ss, 1e-12);
  EXPECT_GT(a.adeq_precision, 4.0);  // Design-Expert's threshold for an adequate signal
  EXPECT_NEAR(a.std_dev, std::sqrt(0.199), 0.001);
  EXPECT_NEAR(a.mean, 43.6082, 1e-4);
}

TEST(BackwardElimination, DropsInsignificantTermsKeepingHierarchy) {
  const Dataset d = test::paper_dataset("bb_runs");
  const auto r = backward_eliminate(d, model_terms("quadratic", d.factor_names), 0.1);
  EXPECT_EQ(r.removed, (std::vector<std::string>{"E^2"}));  // p = 0.16, the only one above 0.1
  for (const auto& c : r.fit.coefficients) EXPECT_LE(c.p, 0.1) << c.name;

  // A main effect with no effect of its own stays while its interaction is in the model.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0, 0.05);
  const Design bb = box_behnken({"A", "B", "C"});
  Dataset h{{"A", "B", "C"}, bb.coded, Eigen::VectorXd(17)};
  for (int i = 0; i < 17; ++i) h.y(i) = 10 + 2 * h.x(i, 1) + 3 * h.x(i, 0) * h.x(i, 1) + noise(rng);
  const auto hr = backward_eliminate(h, model_terms("quadratic", h.factor_names), 0.1);
  std::vector<std::string> kept;
  for (const auto& t : hr.terms) kept.push_back(t.name(h.factor_names));
  EXPECT_NE(std::find(kept.begin(), kept.end(), "A*B"), kept.end());
  EXPECT_NE(std::find(kept.begin(), kept.end(), "A"), kept.end());  // insignificant, kept by hierarchy
  EXPECT_EQ(std::find(kept.begin(), kept.end(), "C^2"), kept.end());
}

TEST(Csv, ErrorsNameTheProblem) {
  auto error_of = [](const std::string& text, const std::string& response) {
    std::istringstream in(text);
    try {
      dataset_from_csv(parse_csv(in), response);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("A,B,y\n1,2,3\n", "aor").find("missing column 'aor'"), std::string::npos);
  EXPECT_NE(error_of("A,B,y\n1,x,3\n", "y").find("row 1, column 'B': 'x'"), std::string::npos);
  EXPECT_NE(error_of("A,B,y\n1,2\n", "y").find("line 2"), std::string::npos);
  std::istringstream ok("# comment\nstd_order,A,B,y\n1,1,2,3\n2,-1,0.5,4\n");
  const Dataset d = dataset_from_csv(parse_csv(ok), "y");
  EXPECT_EQ(d.factor_names, (std::vector<std::string>{"A", "B"}));
  EXPECT_EQ(d.y(1), 4.0);
}

}  // namespace
}  // namespace soilcal::doe

#include "doe/hypothesis_tests.hpp"

namespace soilcal::doe {
namespace {

TEST(SdInterval, TextbookFactorsAndCoverage) {
  // n = 5: chi2(0.975; 4) = 11.143, chi2(0.025; 4) = 0.4844, so s x [0.599, 2.874]; the paper's
  // physical AoR sd 2.001 deg (5 repetitions) is known to 1.20-5.75 deg
  const SdInterval ci = sd_confidence_interval(2.001, 5);
  EXPECT_NEAR(ci.low, 2.001 * 0.5991, 2e-3);
  EXPECT_NEAR(ci.high, 2.001 * 2.8735, 5e-3);
  // coverage over normal samples of 5
  std::mt19937_64 rng(7);
  std::normal_distribution<double> z(0.0, 1.0);
  int covered = 0;
  const int draws = 4000;
  for (int k = 0; k < draws; ++k) {
    double s = 0, s2 = 0;
    for (int i = 0; i < 5; ++i) {
      const double x = z(rng);
      s += x, s2 += x * x;
    }
    const SdInterval c = sd_confidence_interval(std::sqrt((s2 - s * s / 5) / 4), 5);
    covered += c.low <= 1.0 && 1.0 <= c.high;
  }
  EXPECT_NEAR(covered / static_cast<double>(draws), 0.95, 0.015);
  EXPECT_THROW(sd_confidence_interval(1.0, 1), std::invalid_argument);
}

TEST(WelchTTest, PaperVerificationAgainstThePhysicalTest) {
  // Paper Sec. 3.3: simulated 44.034 +- 0.911 against physical 44.32 +- 2.001 (5 repetitions
  // each): "no significant difference".
  const TTestResult r = welch_t_test(44.034, 0.911, 5, 44.32, 2.001, 5);
  EXPECT_NEAR(r.t, (44.034 - 44.32) / std::sqrt(0.911 * 0.911 / 5 + 2.001 * 2.001 / 5), 1e-12);
  EXPECT_GT(r.p, 0.7);
  EXPECT_GT(r.df, 4.0);
  EXPECT_LT(r.df, 8.0);
  // A clearly different mean is detected; t(0.975, 8) = 2.306 with equal sds reduces to Student.
  EXPECT_LT(welch_t_test(40.0, 1.0, 5, 44.32, 1.0, 5).p, 0.001);
  EXPECT_NEAR(welch_t_test(1.0, 1.0, 5, 0.0, 1.0, 5).df, 8.0, 1e-12);
  EXPECT_THROW(welch_t_test(1, 1, 1, 0, 1, 5), std::invalid_argument);
}

}  // namespace
}  // namespace soilcal::doe
