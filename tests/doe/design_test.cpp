#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "doe/csv_table.hpp"
#include "doe/designs/box_behnken.hpp"
#include "doe/designs/central_composite.hpp"
#include "doe/designs/factorial.hpp"
#include "doe/designs/plackett_burman.hpp"
#include "doe/least_squares.hpp"
#include "paper_tables.hpp"

namespace soilcal::doe {
namespace {

std::vector<std::string> names(int k) {
  std::vector<std::string> n;
  for (int j = 0; j < k; ++j) n.push_back(std::string(1, static_cast<char>('A' + j)));
  return n;
}

TEST(PlackettBurman, EveryRunCountIsOrthogonalAndBalanced) {
  for (int n : {8, 12, 16, 20, 24}) {
    SCOPED_TRACE(n);
    const Design d = plackett_burman(names(3), n);
    ASSERT_EQ(d.runs(), n);
    ASSERT_EQ(d.factors(), n - 1);  // 3 factors + n-4 dummy columns kept for error
    EXPECT_EQ(d.factor_names[3], "dummy_1");
    const Eigen::MatrixXd xtx = d.coded.transpose() * d.coded;
    EXPECT_LT((xtx - n * Eigen::MatrixXd::Identity(n - 1, n - 1)).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT(d.coded.colwise().sum().cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(PlackettBurman, TwelveRunsReproduceThePapersTable2) {
  const Design d = plackett_burman({"A", "B", "C", "D", "E", "F", "G", "H", "I"}, 12, 1);
  const auto& rows = test::paper_tables().at("pb_runs").at("rows");
  ASSERT_EQ(d.runs(), 13);
  for (int i = 0; i < 13; ++i)
    for (int j = 0; j < 9; ++j) EXPECT_EQ(d.coded(i, j), rows[i][j].get<double>()) << "run " << i + 1 << " col " << j;
  EXPECT_EQ(d.point_types.back(), PointType::center);
}

TEST(PlackettBurman, RejectsUnsupportedSizes) {
  EXPECT_THROW(plackett_burman(names(3), 10), std::invalid_argument);
  EXPECT_THROW(plackett_burman(names(8), 8), std::invalid_argument);  // k > N-1
}

TEST(BoxBehnken, ThreeFactorsIsThePapersSeventeenRunTable5) {
  const Design d = box_behnken({"D", "E", "I"});
  const auto& rows = test::paper_tables().at("bb_runs").at("rows");
  ASSERT_EQ(d.runs(), 17);
  for (int i = 0; i < 17; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_EQ(d.coded(i, j), rows[i][j].get<double>()) << "run " << i + 1;
}

TEST(BoxBehnken, ThreeToSevenFactorsSupportTheFullQuadratic) {
  const std::map<int, int> edge_runs{{3, 12}, {4, 24}, {5, 40}, {6, 48}, {7, 56}};
  for (const auto& [k, edges] : edge_runs) {
    SCOPED_TRACE(k);
    const Design d = box_behnken(names(k), 3);
    EXPECT_EQ(d.runs(), edges + 3);
    // No run leaves the cube's edges: at most 3 factors away from 0, never a corner.
    Dataset data{names(k), d.coded, Eigen::VectorXd::LinSpaced(d.runs(), 0, 1)};
    const Fit fit = fit_least_squares(data, model_terms("quadratic", data.factor_names));
    EXPECT_TRUE(fit.aliased_terms.empty());
    const Eigen::MatrixXd main = d.coded.transpose() * d.coded;  // main effects orthogonal
    EXPECT_LT((main - Eigen::MatrixXd(main.diagonal().asDiagonal())).cwiseAbs().maxCoeff(), 1e-12);
  }
  // Seven factors: a balanced incomplete block design, every pair varies together in one block (8 runs).
  const Design d7 = box_behnken(names(7), 0);
  for (int a = 0; a < 7; ++a)
    for (int b = a + 1; b < 7; ++b)
      EXPECT_EQ(((d7.coded.col(a).array() != 0) && (d7.coded.col(b).array() != 0)).count(), 8);
  EXPECT_EQ(box_behnken(names(5)).runs(), 46);
  EXPECT_THROW(box_behnken(names(2)), std::invalid_argument);
  EXPECT_THROW(box_behnken(names(8)), std::invalid_argument);
}

TEST(CentralComposite, FaceCenteredAndRotatable) {
  const Design face = central_composite(names(3), CcdAlpha::face_centered, 6);
  EXPECT_EQ(face.runs(), 8 + 6 + 6);
  EXPECT_EQ(face.coded.cwiseAbs().maxCoeff(), 1.0);
  const Design rot = central_composite(names(2), CcdAlpha::rotatable, 5);
  EXPECT_NEAR(rot.coded.cwiseAbs().maxCoeff(), std::sqrt(2.0), 1e-12);
  // Rotatable: the prediction variance depends only on the distance from the centre.
  Dataset data{names(2), rot.coded, Eigen::VectorXd::LinSpaced(rot.runs(), 0, 1)};
  const Fit fit = fit_least_squares(data, model_terms("quadratic", data.factor_names));
  for (double r : {0.5, 1.0, 1.3}) {
    const double v_axis = fit.prediction_variance_factor(Eigen::Vector2d(r, 0));
    const double v_diag = fit.prediction_variance_factor(Eigen::Vector2d(r / std::sqrt(2.0), r / std::sqrt(2.0)));
    EXPECT_NEAR(v_axis, v_diag, 1e-12);
  }
  // The face-centred design is not rotatable, which the same check shows.
  Dataset fdata{names(3), face.coded, Eigen::VectorXd::LinSpaced(face.runs(), 0, 1)};
  const Fit ffit = fit_least_squares(fdata, model_terms("quadratic", fdata.factor_names));
  EXPECT_GT(std::abs(ffit.prediction_variance_factor(Eigen::Vector3d(1, 0, 0)) -
                     ffit.prediction_variance_factor(Eigen::Vector3d(1, 1, 1) / std::sqrt(3.0))), 1e-3);
}

TEST(FullFactorial, TwoAndThreeLevels) {
  const Design f2 = full_factorial_2level(names(4), 2);
  EXPECT_EQ(f2.runs(), 18);
  std::set<std::vector<double>> rows;
  for (int i = 0; i < 16; ++i) rows.insert({f2.coded(i, 0), f2.coded(i, 1), f2.coded(i, 2), f2.coded(i, 3)});
  EXPECT_EQ(rows.size(), 16u);
  const Design f3 = full_factorial_3level(names(3));
  EXPECT_EQ(f3.runs(), 27);
  EXPECT_EQ(std::count(f3.point_types.begin(), f3.point_types.end(), PointType::center), 1);
  Dataset data{names(3), f3.coded, Eigen::VectorXd::LinSpaced(27, 0, 1)};
  EXPECT_TRUE(fit_least_squares(data, model_terms("quadratic", data.factor_names)).aliased_terms.empty());
}

TEST(Factor, CodedNaturalRoundTripLinearAndLog) {
  const Factor lin{"D", 0.45, 0.75};
  EXPECT_DOUBLE_EQ(lin.to_natural(-1), 0.45);
  EXPECT_DOUBLE_EQ(lin.to_natural(0), 0.6);
  EXPECT_NEAR(lin.to_coded(0.734), 0.8933333333, 1e-9);
  const Factor log{"S_n", 1e5, 1e7, "N/m^3", true};
  EXPECT_NEAR(log.to_natural(0), 1e6, 1e-6);  // geometric mean
  EXPECT_NEAR(log.to_coded(log.to_natural(0.37)), 0.37, 1e-12);
  EXPECT_THROW((Factor{"x", 1, 1}.validate()), std::invalid_argument);
  EXPECT_THROW((Factor{"x", -1, 1, "", true}.validate()), std::invalid_argument);
  const auto parsed = parse_factor_list("D:0.45:0.75,E:0.15:0.25,S:1e5:1e7:log");
  ASSERT_EQ(parsed.size(), 3u);
  EXPECT_TRUE(parsed[2].log_scale);
  EXPECT_THROW(parse_factor_list("D:0.45"), std::invalid_argument);
  EXPECT_THROW(parse_factor_list("D:abc:1"), std::invalid_argument);
  EXPECT_THROW(parse_factor_list("D:1:0"), std::invalid_argument);
}

TEST(RunOrder, SeededPermutation) {
  Design a = box_behnken(names(3)), b = box_behnken(names(3)), c = box_behnken(names(3));
  randomize_run_order(a, 1);
  randomize_run_order(b, 1);
  randomize_run_order(c, 2);
  EXPECT_EQ(a.run_order, b.run_order);
  EXPECT_NE(a.run_order, c.run_order);
  std::vector<int> sorted = a.run_order;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < 17; ++i) EXPECT_EQ(sorted[static_cast<std::size_t>(i)], i + 1);
  // Pinned: a campaign's run order must not change between platforms or releases.
  EXPECT_EQ(a.run_order, (std::vector<int>{8, 2, 5, 4, 3, 7, 9, 16, 14, 6, 12, 17, 11, 13, 1, 15, 10}));
}

TEST(DesignCsv, ExportsCodedAndNaturalAndReadsBack) {
  const auto factors = parse_factor_list("D:0.45:0.75,E:0.15:0.25,I:0.325:0.725");
  const Design d = box_behnken({"D", "E", "I"});
  std::istringstream in(to_csv(d, factors));
  const CsvTable t = parse_csv(in);
  ASSERT_EQ(t.cells.size(), 17u);
  EXPECT_EQ(t.columns, (std::vector<std::string>{"std_order", "run_order", "point_type", "D", "E", "I",
                                                 "D_natural", "E_natural", "I_natural"}));
  EXPECT_EQ(t.cells[0][3], "-1");
  EXPECT_EQ(t.cells[0][6], "0.45");
  EXPECT_EQ(t.cells[16][2], "center");
}

}  // namespace
}  // namespace soilcal::doe
