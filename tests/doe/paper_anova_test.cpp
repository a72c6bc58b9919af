// Statistics tested against published numbers: Table A1, Table A2 and Eq. 8 of the paper,
// recomputed from its own run tables (../shared/seed/paper_tables.json).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "doe/anova.hpp"
#include "paper_tables.hpp"

namespace soilcal::doe {
namespace {
using test::paper_dataset;
using test::paper_tables;

// Half a unit of the last digit printed in the paper ("29.11" -> 0.005), read off the JSON text.
double printed_tolerance(const nlohmann::json& value) {
  const std::string text = value.dump();
  const auto dot = text.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(text.size() - dot - 1);
  return 0.5 * std::pow(10.0, -decimals) + 1e-12;
}

#define EXPECT_PRINTED(ours, printed) EXPECT_NEAR(ours, (printed).get<double>(), printed_tolerance(printed))

const AnovaRow& row(const Anova& a, const std::string& source) {
  for (const auto& r : a.terms)
    if (r.source == source) return r;
  throw std::runtime_error("no ANOVA row " + source);
}

const Coefficient& coef(const Fit& f, const std::string& name) {
  for (const auto& c : f.coefficients)
    if (c.name == name) return c;
  throw std::runtime_error("no coefficient " + name);
}

TEST(PaperTableA1, PlackettBurmanMainEffectsAnovaToPrintedDigits) {
  const Dataset d = paper_dataset("pb_runs", /*skip_center=*/true);
  ASSERT_EQ(d.y.size(), 12);
  const Fit fit = fit_least_squares(d, model_terms("linear", d.factor_names));
  const Anova a = anova(d, fit);
  const auto& table = paper_tables().at("pb_anova_table_A1");

  EXPECT_EQ(a.model.df, table["model"]["df"].get<int>());
  EXPECT_EQ(a.residual.df, 2);
  EXPECT_PRINTED(a.model.ss, table["model"]["ss"]);
  EXPECT_PRINTED(*a.model.F, table["model"]["F"]);
  EXPECT_PRINTED(*a.model.p, table["model"]["p"]);
  for (const auto& [name, printed] : table["terms"].items()) {
    SCOPED_TRACE(name);
    const AnovaRow& r = row(a, name);
    EXPECT_EQ(r.df, 1);
    EXPECT_PRINTED(r.ss, printed["ss"]);
    EXPECT_PRINTED(*r.F, printed["F"]);
    EXPECT_PRINTED(*r.p, printed["p"]);
  }
}

// Table A2 and Eq. 8 print D where Table 5's column is E and vice versa. Fitting bb_runs with
// its columns as labelled reproduces every printed number only under that exchange.
const std::map<std::string, std::string> kPrintedToColumns{
    {"D", "E"}, {"E", "D"}, {"I", "I"}, {"DE", "D*E"}, {"DI", "E*I"},
    {"EI", "D*I"}, {"D2", "E^2"}, {"E2", "D^2"}, {"I2", "I^2"}};

TEST(PaperTableA2, BoxBehnkenQuadraticAnovaToPrintedDigits) {
  const Dataset d = paper_dataset("bb_runs");
  ASSERT_EQ(d.y.size(), 17);
  const Fit fit = fit_least_squares(d, model_terms("quadratic", d.factor_names));
  const Anova a = anova(d, fit);
  const auto& table = paper_tables().at("bb_anova_table_A2");

  EXPECT_EQ(a.model.df, 9);
  EXPECT_PRINTED(a.model.ss, table["model"]["ss"]);
  EXPECT_PRINTED(a.model.ms, table["model"]["ms"]);
  EXPECT_PRINTED(*a.model.p, table["model"]["p"]);
  EXPECT_EQ(a.residual.df, 7);
  EXPECT_PRINTED(a.residual.ss, table["residual"]["ss"]);
  EXPECT_PRINTED(a.residual.ms, table["residual"]["ms"]);
  ASSERT_TRUE(a.lack_of_fit.has_value());
  EXPECT_EQ(a.lack_of_fit->lack_of_fit.df, 3);
  EXPECT_PRINTED(a.lack_of_fit->lack_of_fit.ss, table["lack_of_fit"]["ss"]);
  EXPECT_PRINTED(a.lack_of_fit->lack_of_fit.ms, table["lack_of_fit"]["ms"]);
  EXPECT_PRINTED(*a.lack_of_fit->lack_of_fit.p, table["lack_of_fit"]["p"]);
  EXPECT_EQ(a.lack_of_fit->pure_error.df, 4);
  EXPECT_PRINTED(a.lack_of_fit->pure_error.ss, table["pure_error"]["ss"]);
  EXPECT_PRINTED(a.lack_of_fit->pure_error.ms, table["pure_error"]["ms"]);
  EXPECT_EQ(a.total.df, 16);
  EXPECT_PRINTED(a.total.ss, table["total"]["ss"]);
  EXPECT_PRINTED(a.r2, table["r2"]);
  EXPECT_PRINTED(a.adj_r2, table["adj_r2"]);
  EXPECT_PRINTED(a.cv_percent, table["cv_percent"]);

  for (const auto& [printed_name, printed_ss] : table["terms_as_printed"].items()) {
    SCOPED_TRACE(printed_name);
    EXPECT_PRINTED(row(a, kPrintedToColumns.at(printed_name)).ss, printed_ss);
  }
}

TEST(PaperTableA2, PrintedLabelsDandEAreSwappedRelativeToTable5Columns) {
  const Dataset d = paper_dataset("bb_runs");
  const Anova a = anova(d, fit_least_squares(d, model_terms("quadratic", d.factor_names)));
  const auto& printed = paper_tables().at("bb_anova_table_A2").at("terms_as_printed");
  // Read literally, the labels disagree far beyond rounding...
  EXPECT_GT(std::abs(row(a, "D").ss - printed["D"].get<double>()), 5.0);
  EXPECT_GT(std::abs(row(a, "D^2").ss - printed["D2"].get<double>()), 5.0);
  // ...and agree once D and E are exchanged.
  EXPECT_NEAR(row(a, "E").ss, printed["D"].get<double>(), 0.005);
  EXPECT_NEAR(row(a, "D^2").ss, printed["E2"].get<double>(), 0.005);
}

TEST(PaperEquation8, CodedCoefficientsUnderTheDESwap) {
  const Dataset d = paper_dataset("bb_runs");
  const Fit fit = fit_least_squares(d, model_terms("quadratic", d.factor_names));
  // Eq. 8 as printed (text, so the printed digits set the tolerance), with D and E exchanged
  // back to Table 5's columns.
  const std::map<std::string, std::string> eq8{
      {"intercept", "42.55"}, {"E", "-0.9625"}, {"D", "0.4013"},   {"I", "0.5613"},
      {"D*E", "-0.8850"},     {"E*I", "1.03"},  {"D*I", "1.64"},   {"E^2", "0.3412"},
      {"D^2", "1.37"},        {"I^2", "0.5337"}};
  for (const auto& [name, printed] : eq8) {
    SCOPED_TRACE(name);
    EXPECT_PRINTED(coef(fit, name).estimate, nlohmann::json::parse(printed));
  }
  EXPECT_TRUE(fit.aliased_terms.empty());
}

}  // namespace
}  // namespace soilcal::doe
