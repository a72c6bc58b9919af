// After a failed verification the next solution comes from the surface refitted with the
// verification's runs (refitted_solution): on a surface whose runs read 2 deg above the truth,
// the refit moves the target's level surface so that the next point is nearer the target than
// the one that failed, and never the same point again.
#include <gtest/gtest.h>

#include <cmath>

#include "doe/designs/box_behnken.hpp"
#include "service/campaign/campaign_spec.hpp"
#include "service/pipeline/stages.hpp"

namespace soilcal::service {
namespace {

using nlohmann::json;

// The truth, in the surface's coded units (A, B, C: surface energy, friction, steel friction).
double truth_deg(double a, double b, double c) { return 42.0 + 3.0 * a - 2.0 * b + 1.0 * c + 0.5 * a * b; }

SurfaceDesign design() {
  return {{{"kind", "box_behnken"}},
          {{"I", 0.5, 1.0}, {"D", 0.3, 0.6}, {"G", 0.4, 0.8}},
          {{"I", "jkr_surface_energy_J_m2"}, {"D", "soil_soil_static_friction"}, {"G", "soil_steel_static_friction"}},
          {},
          3,
          1,
          {}};
}

// A Box-Behnken surface whose runs read `offset_deg` above the truth (noise-free).
SurfaceAnalysis surface_reading_high(const CampaignSpec& spec, double offset_deg) {
  const doe::Design d = doe::box_behnken({"I", "D", "G"}, 5);
  SurfaceAnalysis a;
  for (Eigen::Index i = 0; i < d.coded.rows(); ++i) {
    const double x[3] = {d.coded(i, 0), d.coded(i, 1), d.coded(i, 2)};
    a.observations.push_back({{{"I", x[0]}, {"D", x[1]}, {"G", x[2]}}, truth_deg(x[0], x[1], x[2]) + offset_deg, 1});
  }
  // the first solution of that surface: solved by the refit of the runs alone
  const auto first = refitted_solution(spec, design(), a, {});
  EXPECT_TRUE(first.has_value());
  if (first) a.solutions.push_back(*first);
  return a;
}

TEST(SurfaceRefit, TheNextSolutionLearnsFromTheMiss) {
  const auto spec = std::get<CampaignSpec>(parse_campaign_spec(json::object()));
  const SurfaceAnalysis surface = surface_reading_high(spec, 2.0);
  ASSERT_EQ(surface.solutions.size(), 1u);
  const TargetSolution& tried = surface.solutions.front();
  EXPECT_NEAR(tried.predicted, spec.target.mean_deg, 1e-3);
  const double tried_truth = truth_deg(tried.coded.at("I"), tried.coded.at("D"), tried.coded.at("G"));
  EXPECT_NEAR(tried_truth, spec.target.mean_deg - 2.0, 1e-3);  // the verification misses by 2 deg

  // the verification: 5 runs at the tried point reading the truth
  const auto next = refitted_solution(spec, design(), surface, {{tried.coded, tried_truth, 5}});
  ASSERT_TRUE(next.has_value());
  EXPECT_NEAR(next->predicted, spec.target.mean_deg, 1e-3);
  const double next_truth = truth_deg(next->coded.at("I"), next->coded.at("D"), next->coded.at("G"));
  EXPECT_LT(std::abs(next_truth - spec.target.mean_deg), std::abs(tried_truth - spec.target.mean_deg) - 0.5)
      << "the refitted solution reads " << next_truth << " deg";
  double moved = 0.0;
  for (const char* s : {"I", "D", "G"}) moved = std::max(moved, std::abs(next->coded.at(s) - tried.coded.at(s)));
  EXPECT_GE(moved, 0.2) << "the same point again";
  // natural values follow the design's ranges
  EXPECT_NEAR(next->values.at("jkr_surface_energy_J_m2"), 0.75 + 0.25 * next->coded.at("I"), 1e-12);
  EXPECT_EQ(next->parameters.at("jkr_surface_energy_J_m2"), next->values.at("jkr_surface_energy_J_m2"));
}

TEST(SurfaceRefit, ASurfaceStoredWithoutItsRunsKeepsItsOwnRanking) {
  const auto spec = std::get<CampaignSpec>(parse_campaign_spec(json::object()));
  SurfaceAnalysis surface = surface_reading_high(spec, 2.0);
  const FactorValues tried = surface.solutions.front().coded;
  surface.observations.clear();
  EXPECT_FALSE(refitted_solution(spec, design(), surface, {{tried, 42.0, 5}}).has_value());
}

}  // namespace
}  // namespace soilcal::service
