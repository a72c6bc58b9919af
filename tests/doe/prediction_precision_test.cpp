// The prediction variance of a design against its textbook properties (doe/prediction_precision.hpp).
#include <gtest/gtest.h>

#include <stdexcept>

#include "doe/designs/box_behnken.hpp"
#include "doe/least_squares.hpp"
#include "doe/prediction_precision.hpp"

namespace soilcal::doe {
namespace {

Dataset with_responses(const Eigen::MatrixXd& coded, const std::vector<std::string>& names) {
  Eigen::VectorXd y(coded.rows());
  for (Eigen::Index i = 0; i < y.size(); ++i) y(i) = 40.0 + 3.0 * coded(i, 0) - coded(i, 1) + 0.1 * (i % 3);
  return {names, coded, y, "aor_deg"};
}

TEST(PredictionPrecision, BoxBehnkenLeveragesAreTheTextbooks) {
  // Box-Behnken, 3 factors, 5 centre points, full quadratic (p = 10): the centre is predicted
  // from the centre runs alone (1/5), so the 12 edge midpoints share the other 9 of the
  // leverages' sum p: 0.75 each.
  const std::vector<std::string> names{"A", "B", "C"};
  const Design d = box_behnken(names, 5);
  const auto terms = model_terms("quadratic", names);
  EXPECT_NEAR(max_prediction_variance_factor(d.coded, terms), 0.75, 1e-12);
  const Fit fit = fit_least_squares(with_responses(d.coded, names), terms);
  EXPECT_NEAR(fit.prediction_variance_factor(Eigen::VectorXd::Zero(3)), 0.2, 1e-12);
  EXPECT_NEAR(fit.leverage.sum(), 10.0, 1e-9);
  EXPECT_NEAR(fit.leverage.maxCoeff(), max_prediction_variance_factor(d.coded, terms), 1e-12);
}

TEST(PredictionPrecision, ReplicatingTheDesignDividesTheFactor) {
  const std::vector<std::string> names{"A", "B", "C"};
  const Design d = box_behnken(names, 3);
  const auto terms = model_terms("quadratic", names);
  Eigen::MatrixXd twice(2 * d.coded.rows(), d.coded.cols());
  twice << d.coded, d.coded;
  EXPECT_NEAR(max_prediction_variance_factor(twice, terms), max_prediction_variance_factor(d.coded, terms) / 2, 1e-12);
  EXPECT_THROW(max_prediction_variance_factor(d.coded.topRows(8), terms), std::invalid_argument);
}

TEST(PredictionPrecision, ReplicatesForAStandardError) {
  // sigma sqrt(0.75 / r) <= 1 deg: r >= 0.75 x 2.5^2 = 4.69 -> 5 at sigma 2.5; 1 at sigma 1.
  EXPECT_EQ(replicates_for_prediction_se(0.75, 2.5, 1.0, 20), 5);
  EXPECT_EQ(replicates_for_prediction_se(0.75, 1.0, 1.0, 20), 1);
  EXPECT_EQ(replicates_for_prediction_se(0.75, 2.0, 1.0, 20), 3);  // exactly 3.0: no extra replicate
  EXPECT_EQ(replicates_for_prediction_se(0.75, 10.0, 1.0, 20), 20);
  EXPECT_EQ(replicates_for_prediction_se(0.75, 0.0, 1.0, 20), 1);
  EXPECT_THROW(replicates_for_prediction_se(0.75, 1.0, 0.0, 20), std::invalid_argument);
}

}  // namespace
}  // namespace soilcal::doe
