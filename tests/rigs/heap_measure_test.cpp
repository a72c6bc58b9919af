// The AoR measurement on synthetic cones of particles with known angles.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "core/rigs/heap_measure.hpp"
#include "core/rigs/run_control.hpp"

namespace soilcal::core {
namespace {

// A cone of base radius rb and angle theta built of spheres of radius r: surface spheres
// (uniform over the base area, centres jittered by +-0.1 r along the vertical), a filled
// interior, and a toe of single spheres on the plate beyond the foot.
void synthetic_cone(double theta_deg, std::uint64_t seed, std::vector<Vec3>& x, std::vector<double>& rad) {
  const double rb = 0.1, r = 2e-3, t = std::tan(theta_deg * std::numbers::pi / 180.0);
  std::mt19937_64 rng(seed);
  x.clear();
  rad.clear();
  for (int i = 0; i < 20000; ++i) {  // surface
    const double rr = rb * std::sqrt(uniform01(rng)), phi = 2 * std::numbers::pi * uniform01(rng);
    const double top = (rb - rr) * t + r + 0.1 * r * (2 * uniform01(rng) - 1);
    x.push_back({rr * std::cos(phi), rr * std::sin(phi), top - r});
    rad.push_back(r);
  }
  for (int i = 0; i < 5000; ++i) {  // interior, at least two diameters below the surface
    const double rr = rb * std::sqrt(uniform01(rng)), phi = 2 * std::numbers::pi * uniform01(rng);
    const double depth = ((rb - rr) * t - 4 * r) * uniform01(rng);
    if (depth <= r) continue;
    x.push_back({rr * std::cos(phi), rr * std::sin(phi), depth});
    rad.push_back(r);
  }
  for (int i = 0; i < 300; ++i) {  // toe: single spheres on the plate
    const double rr = rb * (1.0 + 0.3 * uniform01(rng)), phi = 2 * std::numbers::pi * uniform01(rng);
    x.push_back({rr * std::cos(phi), rr * std::sin(phi), r});
    rad.push_back(r);
  }
}

class SyntheticCone : public ::testing::TestWithParam<double> {};

TEST_P(SyntheticCone, AngleWithinHalfADegree) {
  const double theta = GetParam();
  std::vector<Vec3> x;
  std::vector<double> rad;
  synthetic_cone(theta, 11, x, rad);
  const HeapMeasurement m = measure_heap(x, rad, HeapMeasureSpec{});
  ASSERT_EQ(m.valid_sectors, 8);
  EXPECT_NEAR(m.aor_deg, theta, 0.5);
  for (const auto& a : m.sectors_deg) {
    ASSERT_TRUE(a);
    EXPECT_NEAR(*a, theta, 1.0);
  }
  EXPECT_NEAR(m.silhouette_deg, theta, 0.5);
  ASSERT_EQ(m.silhouette_fits.size(), 4u);
  const double h = 0.1 * std::tan(theta * std::numbers::pi / 180.0) + 2e-3;
  EXPECT_NEAR(m.heap_height_m, h, 0.4e-3);
  EXPECT_NEAR(m.base_radius_m, 0.1 + 2e-3 / std::tan(theta * std::numbers::pi / 180.0), 3e-3);
}

INSTANTIATE_TEST_SUITE_P(Angles, SyntheticCone, ::testing::Values(20.0, 35.0, 50.0));

TEST(HeapMeasure, FlankRuleSkipsTopAndToe) {
  std::vector<Vec3> x;
  std::vector<double> rad;
  synthetic_cone(35.0, 3, x, rad);
  const HeapMeasurement m = measure_heap(x, rad, HeapMeasureSpec{});
  for (const FlankFit& f : m.sector_fits) {
    int on = 0;
    for (const ProfilePoint& p : f.profile) {
      if (!p.on_flank) continue;
      ++on;
      EXPECT_GT(p.r_m, 0.15 * 0.1);   // the top 20 % of the height is outside the flank ...
      EXPECT_LT(p.r_m, 0.1 * 1.02);   // ... and so is the toe
    }
    EXPECT_EQ(on, f.points);
    EXPECT_GT(on, 20);
    EXPECT_GT(f.r2, 0.99);
  }
}

TEST(HeapMeasure, BadSpecNamesTheField) {
  HeapMeasureSpec s;
  s.sectors = 0;
  try {
    measure_heap({}, {}, s);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("measure.sectors = 0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[1, 360]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(measure_heap({{0, 0, 0}}, {}, HeapMeasureSpec{}), std::invalid_argument);
}

}  // namespace
}  // namespace soilcal::core
