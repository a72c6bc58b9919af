// The AoR measurement on synthetic cones of particles with known angles.
#include <gtest/gtest.h>

#include <array>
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

// The whole-heap estimators (issue 14) on the same cones: the surface-based ones see a cone.
class WholeHeapOnSurfaceCone : public ::testing::TestWithParam<double> {};

TEST_P(WholeHeapOnSurfaceCone, FlanksViewsAndEnvelopeWithinHalfADegree) {
  const double theta = GetParam();
  std::vector<Vec3> x;
  std::vector<double> rad;
  synthetic_cone(theta, 5, x, rad);
  const HeapMeasurement m = measure_heap(x, rad, HeapMeasureSpec{});
  ASSERT_EQ(m.valid_flanks, 16);
  EXPECT_NEAR(m.flank_deg, theta, 0.5);
  for (const FlankFit& f : m.azimuth_fits) EXPECT_NEAR(f.angle_deg.value_or(0.0), theta, 1.5);
  ASSERT_EQ(m.valid_views, 16);
  EXPECT_NEAR(m.views_deg, theta, 0.5);
  ASSERT_TRUE(m.envelope_deg);
  EXPECT_NEAR(*m.envelope_deg, theta, 0.5);
}

INSTANTIATE_TEST_SUITE_P(Angles, WholeHeapOnSurfaceCone, ::testing::Values(25.0, 35.0, 45.0, 60.0));

// A solid cone (base radius rb, angle theta) filled with spheres of radius r at random
// positions (uniform in the cone, overlaps allowed, ~1.5 spheres per (2r)^3), each sphere
// inside the surface, with a toe of single spheres beyond the foot. `lumps` Gaussian bumps of
// height +-3 r and width ~8 r (alternating signs) and a vertical jitter of +-`jitter` r make
// the surface lumpy and noisy; the underlying cone has the angle theta.
void solid_cone(double theta_deg, std::uint64_t seed, int lumps, double jitter, std::vector<Vec3>& x,
                std::vector<double>& rad) {
  const double rb = 0.1, r = 2e-3, t = std::tan(theta_deg * std::numbers::pi / 180.0), top = rb * t + 3 * r;
  std::mt19937_64 rng(seed);
  struct Lump { double x, y, amp; };
  std::vector<Lump> bumps;
  for (int k = 0; k < lumps; ++k) {
    const double rr = rb * (0.2 + 0.7 * uniform01(rng)), phi = 2 * std::numbers::pi * uniform01(rng);
    bumps.push_back({rr * std::cos(phi), rr * std::sin(phi), (k % 2 ? 3.0 : -3.0) * r});
  }
  auto surface = [&](double px, double py) {
    double h = (rb - std::hypot(px, py)) * t;
    for (const Lump& l : bumps) h += l.amp * std::exp(-((px - l.x) * (px - l.x) + (py - l.y) * (py - l.y)) / (2 * 16 * r * r));
    return h;
  };
  x.clear();
  rad.clear();
  const double inset = r / std::cos(std::atan(t));  // a centre this far below the surface line touches it
  const double volume = std::numbers::pi * rb * rb * rb * t / 3;
  const auto n = static_cast<long>(1.5 * volume / (8 * r * r * r));
  while (static_cast<long>(x.size()) < n) {
    const Vec3 c{rb * (2 * uniform01(rng) - 1), rb * (2 * uniform01(rng) - 1), r + (top - r) * uniform01(rng)};
    const double dz = jitter * r * (2 * uniform01(rng) - 1);
    if (c.z > surface(c.x, c.y) - inset + dz) continue;
    x.push_back(c);
    rad.push_back(r);
  }
  for (int i = 0; i < 300; ++i) {  // toe
    const double rr = rb * (1.0 + 0.3 * uniform01(rng)), phi = 2 * std::numbers::pi * uniform01(rng);
    x.push_back({rr * std::cos(phi), rr * std::sin(phi), r});
    rad.push_back(r);
  }
}

struct ConeCase {
  double theta_deg;
  int lumps;
  double jitter;
  double tolerance_deg;
};

class WholeHeapOnSolidCone : public ::testing::TestWithParam<ConeCase> {};

TEST_P(WholeHeapOnSolidCone, EveryEstimatorNearTheAngle) {
  const ConeCase c = GetParam();
  std::vector<Vec3> x;
  std::vector<double> rad;
  solid_cone(c.theta_deg, 9, c.lumps, c.jitter, x, rad);
  const HeapMeasurement m = measure_heap(x, rad, HeapMeasureSpec{});
  for (const HeapEstimate& e : heap_estimates(m)) {
    ASSERT_TRUE(e.deg) << heap_estimator_name(e.estimator);
    EXPECT_NEAR(*e.deg, c.theta_deg, c.tolerance_deg) << heap_estimator_name(e.estimator);
  }
}

// smooth solid cones: 0.5 deg; lumpy and noisy ones (12 bumps, +-0.5 r): 0.5 deg for the
// estimators that average the whole heap is asserted in the test below, 2 deg here for all
INSTANTIATE_TEST_SUITE_P(Cones, WholeHeapOnSolidCone,
                         ::testing::Values(ConeCase{25, 0, 0.1, 0.5}, ConeCase{40, 0, 0.1, 0.5},
                                           ConeCase{60, 0, 0.1, 0.5}, ConeCase{25, 12, 0.5, 2.0},
                                           ConeCase{40, 12, 0.5, 2.0}, ConeCase{60, 12, 0.5, 2.0}));

// On lumpy cones the averaging estimators stay nearly unbiased: over 8 seeds the mean envelope
// and centroid angles are within 0.5 deg of the cone's, the line fits (flanks, views) within
// 1 deg (measured -0.7 deg at 30 deg: a bump near the top raises H and moves the band).
TEST(HeapMeasure, WholeHeapEstimatorsUnbiasedOnLumpyCones) {
  for (double theta : {30.0, 50.0}) {
    std::array<double, 4> sum{};
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      std::vector<Vec3> x;
      std::vector<double> rad;
      solid_cone(theta, seed, 12, 0.5, x, rad);
      const HeapMeasurement m = measure_heap(x, rad, HeapMeasureSpec{});
      sum[0] += m.flank_deg, sum[1] += m.views_deg, sum[2] += m.envelope_deg.value_or(0), sum[3] += m.centroid_deg.value_or(0);
    }
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(sum[k] / 8, theta, k < 2 ? 1.0 : 0.5) << "estimator " << k << " at " << theta << " deg";
  }
}

TEST(HeapMeasure, EstimatesListEveryEstimatorInOrder) {
  std::vector<Vec3> x;
  std::vector<double> rad;
  synthetic_cone(35.0, 2, x, rad);
  HeapMeasureSpec s;
  s.flank_azimuths = 24;
  s.silhouette_views = 4;
  const HeapMeasurement m = measure_heap(x, rad, s);
  const std::vector<HeapEstimate> e = heap_estimates(m);
  ASSERT_EQ(e.size(), all_heap_estimators.size());
  for (std::size_t k = 0; k < e.size(); ++k) EXPECT_EQ(e[k].estimator, all_heap_estimators[k]);
  EXPECT_EQ(*e[0].deg, m.aor_deg);
  EXPECT_EQ(e[0].parts_deg.size(), 8u);
  EXPECT_EQ(e[2].parts_deg.size(), 24u);
  EXPECT_EQ(e[3].parts_deg.size(), 8u);
  EXPECT_EQ(e[3].count, 8);
  EXPECT_EQ(heap_estimator_name(HeapEstimator::envelope), "envelope");
  EXPECT_EQ(e[4].count, 1);
  // no particle: nothing to fit, no throw
  const HeapMeasurement empty = measure_heap({}, {}, s);
  EXPECT_FALSE(heap_estimates(empty)[4].deg);
  EXPECT_FALSE(heap_estimates(empty)[2].deg);
}

TEST(HeapMeasure, BadEstimatorSpecNamesTheField) {
  HeapMeasureSpec s;
  s.flank_azimuths = 0;
  EXPECT_THROW(
      try { measure_heap({}, {}, s); } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("measure.flank_azimuths"), std::string::npos) << e.what();
        throw;
      },
      std::invalid_argument);
  s = HeapMeasureSpec{};
  s.silhouette_views = 181;
  EXPECT_THROW(measure_heap({}, {}, s), std::invalid_argument);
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
