// Steepest path, target solving and residual diagnosis on the paper's data and on synthetic data
// with a known answer.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "doe/anova.hpp"
#include "doe/designs/box_behnken.hpp"
#include "doe/solve_target.hpp"
#include "doe/steepest_path.hpp"
#include "doe/term_diagnosis.hpp"
#include "paper_tables.hpp"

namespace soilcal::doe {
namespace {

std::vector<Factor> pb_factors() {
  std::vector<Factor> f;
  for (const auto& [name, level] : test::paper_tables().at("pb_levels").items())
    f.push_back({name, level["low"].get<double>(), level["high"].get<double>()});
  return f;
}

TEST(SteepestPath, ReproducesThePapersTable3FromTheScreeningFit) {
  const Dataset d = test::paper_dataset("pb_runs", true);
  const Fit fit = fit_least_squares(d, model_terms("linear", d.factor_names));
  SteepestPathOptions opt;
  opt.rule = StepRule::sign_only;  // the paper moves each factor a quarter of its range per step
  opt.step_coded = 0.5;
  opt.steps = 5;
  opt.moving = {"D", "E", "I"};
  Eigen::VectorXd start = Eigen::VectorXd::Zero(9);
  start(3) = 1, start(4) = -1, start(8) = -1;  // the low-AoR corner D=0.9, E=0.1, I=0.1
  opt.start_coded = start;
  const SteepestPath path = steepest_path(fit, pb_factors(), 44.32, opt);
  EXPECT_EQ(path.direction, +1);  // the corner predicts below 44.32: ascend
  EXPECT_LT(path.gradient_coded(3), 0);  // friction lowers the screening AoR (the paper's sign)
  const auto& sa = test::paper_tables().at("sa_runs").at("rows");
  for (int s = 0; s < 5; ++s) {
    SCOPED_TRACE(s);
    EXPECT_NEAR(path.points[s].natural(3), sa[s][0].get<double>(), 1e-12);
    EXPECT_NEAR(path.points[s].natural(4), sa[s][1].get<double>(), 1e-12);
    // Table 3 prints I = 0.725 at step 4 where its own constant step gives 0.775 (a known slip).
    EXPECT_NEAR(path.points[s].natural(8), s == 3 ? 0.775 : sa[s][2].get<double>(), 1e-12);
    EXPECT_NEAR(path.points[s].natural(0), 0.4, 1e-12);  // non-moving factors stay at the centre
  }
  // The first-order fit reaches 44.32 only at step 3 (No. 4); the simulations of Table 3 did at
  // No. 3. The screening's own centre run (45.76 against a factorial mean of 41.61) shows the
  // curvature that a first-order path cannot see, which is why the path is run, not trusted.
  ASSERT_TRUE(path.target_step.has_value());
  EXPECT_EQ(*path.target_step, 3);
  EXPECT_LT(path.points[2].predicted, 44.32);
}

TEST(SteepestPath, ProportionalStepsFollowTheGradientAndClipAtBounds) {
  const Dataset d = test::paper_dataset("pb_runs", true);
  const Fit fit = fit_least_squares(d, model_terms("linear", d.factor_names));
  SteepestPathOptions opt;
  opt.moving = {"D", "E", "I"};
  opt.step_coded = 0.4;
  opt.steps = 6;
  const SteepestPath down = steepest_path(fit, pb_factors(), 30.0, opt);  // below the centre: descend
  EXPECT_EQ(down.direction, -1);
  const Eigen::VectorXd g = down.gradient_coded;
  const Eigen::VectorXd step1 = down.points[1].coded - down.points[0].coded;
  EXPECT_NEAR(step1(8), -0.4, 1e-12);                  // I has the largest effect
  EXPECT_NEAR(step1(3), -0.4 * g(3) / g(8), 1e-12);    // D in proportion
  EXPECT_NEAR(step1(0), 0.0, 1e-12);
  for (const auto& p : down.points) EXPECT_LE(p.coded.cwiseAbs().maxCoeff(), 1.0 + 1e-12);
  EXPECT_TRUE(down.points.back().clipped);
  EXPECT_LT(down.points.back().predicted, down.points.front().predicted);
  EXPECT_THROW(steepest_path(fit, pb_factors(), 44, SteepestPathOptions{0.5, 5, StepRule::proportional, {"Z"}, {}, {}}),
               std::invalid_argument);
}

TEST(SolveTarget, FindsSeveralPointsOnThe44_32LevelSurface) {
  const Dataset d = test::paper_dataset("bb_runs");
  const Fit fit = fit_least_squares(d, model_terms("quadratic", d.factor_names));
  const Eigen::VectorXd lo = -Eigen::VectorXd::Ones(3), hi = Eigen::VectorXd::Ones(3);
  const TargetSolveResult r = solve_for_target(fit, lo, hi, 44.32);
  ASSERT_TRUE(r.reachable);
  ASSERT_GE(r.solutions.size(), 3u);
  for (std::size_t i = 0; i < r.solutions.size(); ++i) {
    const auto& s = r.solutions[i];
    EXPECT_NEAR(s.predicted, 44.32, 1e-5);
    EXPECT_LE(s.coded.cwiseAbs().maxCoeff(), 1.0 + 1e-12);
    EXPECT_LT(s.pi_low, 44.32);
    EXPECT_GT(s.pi_high, 44.32);
    if (i > 0) {
      EXPECT_GE(s.distance_to_center, r.solutions[i - 1].distance_to_center);
    }
    for (std::size_t j = 0; j < i; ++j)
      EXPECT_GE((s.coded - r.solutions[j].coded).cwiseAbs().maxCoeff(), SolveTargetOptions{}.min_separation_coded);
  }
  // PI half width = t(0.975, 7) * sqrt(MSE (1 + x0'(X'X)^-1 x0)), t = 2.364624.
  const auto& best = r.solutions.front();
  EXPECT_NEAR(best.pi_high - best.predicted,
              2.364624 * std::sqrt(fit.sigma2 * (1 + fit.prediction_variance_factor(best.coded))), 1e-5);
  // The paper's optimum (D, E, I) = (0.734, 0.151, 0.56) is NOT on the 44.32 surface of its own
  // data: the fit predicts about 46.2 there, outside the prediction interval. Read with D and E
  // exchanged (the labels of Eq. 8 as printed) it predicts 43.7, inside: the paper solved the
  // mislabelled equation. Its verification run (44.03) agrees with the mislabelled prediction.
  const Eigen::Vector3d paper((0.734 - 0.6) / 0.15, (0.151 - 0.2) / 0.05, (0.56 - 0.525) / 0.2);
  const Eigen::Vector3d paper_as_printed(paper(1), paper(0), paper(2));
  const double half_pi = best.pi_high - best.predicted;
  EXPECT_NEAR(fit.predict(paper), 46.25, 0.01);
  EXPECT_GT(std::abs(fit.predict(paper) - 44.32), half_pi);
  EXPECT_LT(std::abs(fit.predict(paper_as_printed) - 44.32), half_pi);
  // Same seed, same answer.
  const TargetSolveResult again = solve_for_target(fit, lo, hi, 44.32);
  EXPECT_EQ(again.solutions.front().coded, best.coded);
}

TEST(SolveTarget, UnreachableTargetSaysSoAndDesirabilityRanksByGoals) {
  const Dataset d = test::paper_dataset("bb_runs");
  const Fit fit = fit_least_squares(d, model_terms("quadratic", d.factor_names));
  const Eigen::VectorXd lo = -Eigen::VectorXd::Ones(3), hi = Eigen::VectorXd::Ones(3);
  const TargetSolveResult none = solve_for_target(fit, lo, hi, 60.0);
  EXPECT_FALSE(none.reachable);
  EXPECT_TRUE(none.solutions.empty());
  EXPECT_LT(none.predicted_max, 60.0);
  EXPECT_GT(none.predicted_max, 46.0);

  SolveTargetOptions opt;
  opt.preference = Preference::desirability;
  opt.factor_goals = {{Goal::in_range, -1, 1}, {Goal::in_range, -1, 1}, {Goal::minimize, -1, 1}};  // least surface energy
  const TargetSolveResult r = solve_for_target(fit, lo, hi, 44.32, opt);
  ASSERT_GE(r.solutions.size(), 2u);
  for (std::size_t i = 1; i < r.solutions.size(); ++i) {
    EXPECT_GE(r.solutions[i - 1].desirability, r.solutions[i].desirability);
    EXPECT_LE(r.solutions.front().coded(2), r.solutions[i].coded(2) + 1e-9);
  }
  const TargetSolveResult plain = solve_for_target(fit, lo, hi, 44.32);
  EXPECT_LT(r.solutions.front().coded(2), plain.solutions.front().coded(2));
}

// Synthetic Box-Behnken data with a known truth.
Dataset synthetic(std::uint64_t seed, double a2b, double held_out) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.15);
  std::uniform_int_distribution<int> coin(0, 1);
  const Design bb = box_behnken({"A", "B", "C"}, 5);
  Dataset d{{"A", "B", "C", "H"}, Eigen::MatrixXd(17, 4), Eigen::VectorXd(17)};
  d.x.leftCols(3) = bb.coded;
  for (int i = 0; i < 17; ++i) {
    const double A = d.x(i, 0), B = d.x(i, 1), C = d.x(i, 2);
    d.x(i, 3) = coin(rng) ? 1.0 : -1.0;  // a column the model does not declare
    d.y(i) = 42 + 0.9 * A - 0.6 * B + 0.4 * C + 0.8 * A * B + 1.1 * A * C + 0.5 * B * C + 1.2 * A * A -
             0.4 * C * C + a2b * A * A * B + held_out * d.x(i, 3) + noise(rng);
  }
  return d;
}

std::vector<Term> quadratic_over_abc() {
  std::vector<Term> t;
  for (Term q : model_terms("quadratic", {"A", "B", "C"})) {
    q.exponents.push_back(0);
    t.push_back(q);
  }
  return t;
}

TEST(TermDiagnosis, NamesAnOmittedCubicTermAndCutsTheRmse) {
  const Dataset d = synthetic(11, 2.0, 0.0);
  const Diagnosis diag = diagnose_terms(d, quadratic_over_abc());
  ASSERT_FALSE(diag.added_terms.empty());
  EXPECT_EQ(diag.added_terms.front(), "A^2*B");
  // Given the quadratic model a Box-Behnken design cannot separate A^2*B from B*C^2
  // (A^2*B + B*C^2 = B on every run): the diagnosis says so instead of guessing.
  const auto& top = diag.rounds[0].candidates.front();
  EXPECT_NE(std::find(top.aliases.begin(), top.aliases.end(), "B*C^2"), top.aliases.end());
  EXPECT_LT(diag.after.rmse, 0.5 * diag.before.rmse);
  ASSERT_TRUE(diag.before.lack_of_fit_p && diag.after.lack_of_fit_p);
  EXPECT_LT(*diag.before.lack_of_fit_p, 0.05);
  EXPECT_GT(*diag.after.lack_of_fit_p, 0.05);
  EXPECT_LT(*diag.after.press, *diag.before.press);
}

TEST(TermDiagnosis, NamesAHeldOutFactor) {
  const Dataset d = synthetic(5, 0.0, 1.5);
  const Diagnosis diag = diagnose_terms(d, quadratic_over_abc());
  ASSERT_FALSE(diag.added_terms.empty());
  EXPECT_EQ(diag.added_terms.front(), "H");
  EXPECT_LT(diag.after.rmse, 0.5 * diag.before.rmse);
}

TEST(TermDiagnosis, AddsNothingWhenTheModelIsRight) {
  EXPECT_TRUE(diagnose_terms(synthetic(1, 0.0, 0.0), quadratic_over_abc()).added_terms.empty());
  // Over many noise draws the family-wise false-alarm rate stays near alpha = 5%.
  int false_alarms = 0;
  for (std::uint64_t seed = 100; seed < 160; ++seed)
    false_alarms += !diagnose_terms(synthetic(seed, 0.0, 0.0), quadratic_over_abc()).added_terms.empty();
  EXPECT_LE(false_alarms, 6) << "of 60";
}

}  // namespace
}  // namespace soilcal::doe
