// The presets' bias against the 1.5 mm particles (presets.hpp, aor_resolution_bias) is the
// resolution study's: recomputed here from its CSV (docs/resolution/aor_resolution.csv, written by
// bench/aor_resolution.sh), so the numbers in the code and the runs in docs/ cannot drift apart.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "core/rigs/presets.hpp"

namespace soilcal::core {
namespace {

using Row = std::map<std::string, std::string>;

std::vector<Row> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::vector<Row> rows;
  std::string line;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
    if (header.empty()) {
      header = cells;
      continue;
    }
    Row r;
    for (std::size_t k = 0; k < header.size() && k < cells.size(); ++k) r[header[k]] = cells[k];
    rows.push_back(r);
  }
  return rows;
}

struct Mean {
  double value = 0.0;
  int n = 0;
};

// mean of `estimator` over the EPSD runs at (radius, K, point) that succeeded
Mean mean_of(const std::vector<Row>& rows, double radius_mm, double k, const std::string& point,
             const std::string& estimator) {
  std::vector<double> v;
  for (const Row& r : rows) {
    const std::string rolling = r.count("rolling") ? r.at("rolling") : "epsd";
    if (r.at("ok") != "true" || rolling != "epsd" || r.at("point") != point) continue;
    if (std::stod(r.at("radius_mm")) != radius_mm || std::stod(r.at("gamma_exponent")) != k) continue;
    if (const std::string& d = r.at(estimator + "_deg"); !d.empty()) v.push_back(std::stod(d));
  }
  if (v.empty()) return {};
  return {std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size()), static_cast<int>(v.size())};
}

// The EPSD runs of `estimator` at (radius, point): at the 1.5 mm reference any K (the factor is 1),
// elsewhere the preset's K. Each value with whether the column stood.
std::vector<std::pair<double, bool>> runs_at(const std::vector<Row>& rows, double radius_mm, std::optional<double> k,
                                             const std::string& point, const std::string& estimator) {
  std::vector<std::pair<double, bool>> v;
  for (const Row& r : rows) {
    if (r.at("ok") != "true" || r.at("rolling") != "epsd" || r.at("point") != point) continue;
    if (std::stod(r.at("radius_mm")) != radius_mm || (k && std::stod(r.at("gamma_exponent")) != *k)) continue;
    if (const std::string& d = r.at(estimator + "_deg"); !d.empty())
      v.emplace_back(std::stod(d), r.at("column_stands") == "true");
  }
  return v;
}

double mean(const std::vector<std::pair<double, bool>>& v) {
  double s = 0.0;
  for (const auto& [x, column] : v) s += x;
  return s / static_cast<double>(v.size());
}

// Over Liu et al.'s PB points: the preset's bias, columns included at the angle they read.
TEST(PresetBias, OverThePlackettBurmanDesignIsTheCornerStudys) {
  const std::vector<Row> rows = read_csv(SOILCAL_CORNERS_CSV);
  ASSERT_GT(rows.size(), 50u) << SOILCAL_CORNERS_CSV;
  for (Preset p : {Preset::quick, Preset::standard}) {
    SCOPED_TRACE(std::string(preset_name(p)));
    const CoarseGraining g = aor_coarse_graining(p);
    const std::string est(heap_estimator_name(g.response));
    ResolutionBias::OverDesign want;
    want.seeds = want.reference_seeds = 1000;
    double sum = 0.0, sum2 = 0.0;
    for (int n = 1; n <= 13; ++n) {
      const std::string point = "liu-pb" + std::to_string(n);
      const auto coarse = runs_at(rows, 1e3 * g.radius_m, g.gamma_exponent, point, est);
      const auto fine = runs_at(rows, 1.5, std::nullopt, point, est);
      if (coarse.empty() || fine.empty()) continue;
      const double b = mean(coarse) - mean(fine);
      ++want.points;
      sum += b;
      sum2 += b * b;
      want.max_abs_deg = std::max(want.max_abs_deg, std::abs(b));
      want.runs += static_cast<int>(coarse.size());
      want.columns += static_cast<int>(std::count_if(coarse.begin(), coarse.end(), [](auto& r) { return r.second; }));
      want.seeds = std::min(want.seeds, static_cast<int>(coarse.size()));
      want.reference_seeds = std::min(want.reference_seeds, static_cast<int>(fine.size()));
    }
    const auto got = aor_resolution_bias(p).pb_design;
    ASSERT_EQ(got.has_value(), want.points > 0);
    if (!got) continue;
    EXPECT_EQ(got->points, want.points);
    EXPECT_NEAR(got->mean_deg, sum / want.points, 0.05);
    EXPECT_NEAR(got->rms_deg, std::sqrt(sum2 / want.points), 0.05);
    EXPECT_NEAR(got->max_abs_deg, want.max_abs_deg, 0.05);
    EXPECT_EQ(got->columns, want.columns);
    EXPECT_EQ(got->runs, want.runs);
    EXPECT_EQ(got->seeds, want.seeds);
    EXPECT_EQ(got->reference_seeds, want.reference_seeds);
  }
}

TEST(PresetBias, IsTheResolutionStudys) {
  const std::vector<Row> rows = read_csv(SOILCAL_RESOLUTION_CSV);
  ASSERT_GT(rows.size(), 50u) << SOILCAL_RESOLUTION_CSV;
  for (Preset p : {Preset::quick, Preset::standard}) {
    SCOPED_TRACE(std::string(preset_name(p)));
    const CoarseGraining g = aor_coarse_graining(p);
    const std::string est(heap_estimator_name(g.response));
    const ResolutionBias b = aor_resolution_bias(p);
    int seeds = 1000, reference_seeds = 1000;
    const std::pair<const char*, std::optional<double>> points[] = {
        {"table6", b.table6_deg}, {"gamma-low", b.gamma_low_deg}, {"gamma-high", b.gamma_high_deg}};
    for (const auto& [point, bias] : points) {
      const Mean coarse = mean_of(rows, 1e3 * g.radius_m, g.gamma_exponent, point, est);
      const Mean fine = mean_of(rows, 1.5, 1.0, point, est);
      ASSERT_GT(coarse.n, 0) << point;
      EXPECT_EQ(bias.has_value(), fine.n > 0) << point;
      if (!bias || fine.n == 0) continue;
      EXPECT_NEAR(*bias, coarse.value - fine.value, 0.05) << point;
      seeds = std::min(seeds, coarse.n);
      reference_seeds = std::min(reference_seeds, fine.n);
    }
    EXPECT_EQ(b.seeds, seeds);
    EXPECT_EQ(b.reference_seeds, reference_seeds);
  }
  const ResolutionBias paper = aor_resolution_bias(Preset::paper);
  EXPECT_EQ(paper.table6_deg, 0.0);
}

}  // namespace
}  // namespace soilcal::core
