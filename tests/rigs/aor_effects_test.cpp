// What the quick-preset AoR rig finds for the paper's PB factors (one factor at a time, the
// others at the centre of their Table 1 ranges). Measured with this engine (EPSD rolling with
// the EDEM-equivalent arm, JKR at the paper's Bond number; see presets.hpp, aor_rig.hpp):
//
//   base / setting                          seed 1   seed 2   seed 3
//   PB centre (gamma 0.55 J/m^2)            49.8     48.1     52.9   deg
//   I low  (gamma 0.1)                      39.5     33.7     39.0
//   I = -0.5 coded (gamma 0.325)            43.5     47.6     37.7   <- near 44.32
//   I high (gamma 1.0)                      87.1     87.3     86.9   (the column stands)
//   gamma = 0, E low (0.1) / high (0.3)     21.6/27.7  22.5/27.8
//   gamma = 0, D low (0.3) / high (0.9)     22.9/25.5  20.0/28.5
//   centre, E low / high                    54.0/33.4  64.8/45.1  48.4/47.9  (no growth)
//   centre, D low / high                    49.1/60.8  64.4/38.0            (no sign)
//
// For comparison, the paper preset (20,598 spheres of 1.5 mm, seed 1): PB centre 45.2 deg (the
// paper's centre run: 45.76), Table 6 29.8 deg (the paper's verification: 44.2; our spheres lack
// the multisphere shapes, and the quick preset's Bond scaling over-sticks, see presets.hpp).
//
// Surface energy dominates: at the paper's Bond number (pull-off / weight ~ 10 at the centre)
// the heap is a slumped cohesive column whose angle varies by +-8 deg between replicates, and the
// rolling and sliding friction effects (+5 deg from low to high for cohesionless spheres) are
// lost in that scatter. The rolling and sliding checks therefore run on cohesionless spheres
// (gamma = 0, everything else at the PB centre), where the replicate spread is ~2 deg.
// Sliding friction: our engine finds a positive effect (+2.6 and +8.5 deg); the paper's PB found
// a negative one (Table A1, D), which for a frictional heap is unusual - in its PB design D is
// confounded with two-factor interactions (a resolution III design), and in a cohesion-dominated
// heap more friction also gives a looser, taller fill column that collapses harder when the
// cylinder is lifted (the centre runs above show that scatter, not a sign).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "core/rigs/presets.hpp"

namespace soilcal::core {
namespace {

// One parameter setting's replicate angles (one per seed) and their summary.
struct Level {
  std::vector<double> deg;
  double mean() const { return std::accumulate(deg.begin(), deg.end(), 0.0) / static_cast<double>(deg.size()); }
  double sd() const {
    double ss = 0.0;
    for (double d : deg) ss += (d - mean()) * (d - mean());
    return std::sqrt(ss / static_cast<double>(deg.size() - 1));
  }
  double se() const { return sd() / std::sqrt(static_cast<double>(deg.size())); }
  double min() const { return *std::min_element(deg.begin(), deg.end()); }
  double max() const { return *std::max_element(deg.begin(), deg.end()); }
  std::string str() const {
    std::string s = std::to_string(mean()).substr(0, 5) + " +- " + std::to_string(sd()).substr(0, 4) + " [";
    for (double d : deg) s += std::to_string(d).substr(0, 5) + " ";
    return s + "]";
  }
};

// Seeds 1..n on the quick preset, read by `estimator` (the quick response is `sectors`).
Level run_level(const SoilParameters& p, int seeds, HeapEstimator estimator = HeapEstimator::sectors) {
  Level l;
  for (int s = 1; s <= seeds; ++s) {
    const AorResult r = run_aor(aor_preset(Preset::quick), p, static_cast<std::uint64_t>(s));
    EXPECT_TRUE(r.ok) << r.error;
    const std::optional<double> deg = r.angle_deg(estimator);
    EXPECT_TRUE(deg.has_value()) << "seed " << s;
    l.deg.push_back(deg.value_or(0.0));
  }
  return l;
}

// An effect judged against the seed scatter, not against one trajectory: the rise must exceed
// three standard errors of the difference of the seed means (Welch's, unequal variances) and
// `min_deg`. With 3-4 seeds per level that is a clear separation rather than a calibrated p
// (the sd itself is uncertain). A claim about one seed's outcome flips whenever the engine's
// bits change (the heap is chaotic); this one holds while the physics does.
void expect_growth(const Level& lo, const Level& hi, double min_deg) {
  const double se = std::hypot(lo.se(), hi.se());
  EXPECT_GT(hi.mean() - lo.mean(), 3.0 * se) << "low " << lo.str() << ", high " << hi.str();
  EXPECT_GT(hi.mean() - lo.mean(), min_deg) << "low " << lo.str() << ", high " << hi.str();
  ::testing::Test::RecordProperty("low_deg", lo.str());
  ::testing::Test::RecordProperty("high_deg", hi.str());
}

SoilParameters cohesionless() {
  SoilParameters p = pb_center();
  p.jkr_surface_energy_J_m2 = 0.0;
  return p;
}

// The friction effects on cohesionless heaps are a few degrees against a sector-angle scatter of
// 0.4-3 deg between seeds, so they are read by the whole-heap `envelope` estimator, the lowest
// seed sd of the resolution study (docs/RESOLUTION.md), over 4 seeds.
TEST(AorEffects, RollingFrictionRaisesTheAngle) {
  SoilParameters lo = cohesionless(), hi = cohesionless();
  lo.soil_soil_rolling_friction = 0.1;
  hi.soil_soil_rolling_friction = 0.3;
  expect_growth(run_level(lo, 4, HeapEstimator::envelope), run_level(hi, 4, HeapEstimator::envelope), 2.0);
}

// Surface energy dominates (cohesive heaps scatter by 4-8 deg, so 4 seeds per level), and the
// target lies between its low and high levels: reachable by continuity in gamma. The bracket is
// on the means, at least two standard errors inside.
TEST(AorEffects, SurfaceEnergyRaisesTheAngleAndBracketsTheTarget) {
  const Level lo = run_level(at_pb_level(pb_center(), "I", -1.0), 4);
  const Level hi = run_level(at_pb_level(pb_center(), "I", 1.0), 4);
  expect_growth(lo, hi, 20.0);
  EXPECT_LT(lo.mean() + 2.0 * lo.se(), 44.32) << lo.str();
  EXPECT_GT(hi.mean() - 2.0 * hi.se(), 44.32) << hi.str();
}

// gamma = 0.325 J/m^2 (I at -0.5 coded, close to Table 6's 0.33), the rest at the PB centre: the
// quick heap lands within 5 deg plus two standard errors of the seed mean of the paper's 44.32
// deg. Not a fidelity claim (quick reads ~10 deg above the 1.5 mm particles at Table 6,
// aor_resolution_bias): it keeps the target inside the quick preset's PB box, which the CI
// campaigns are written against.
TEST(AorEffects, TargetReachedNearTable6SurfaceEnergy) {
  const Level l = run_level(at_pb_level(pb_center(), "I", -0.5), 4);
  EXPECT_NEAR(l.mean(), 44.32, 5.0 + 2.0 * l.se()) << l.str();
  RecordProperty("aor_deg", l.str());
}

TEST(AorEffects, SlidingFrictionEffectOnCohesionlessSpheres) {
  SoilParameters lo = cohesionless(), hi = cohesionless();
  lo.soil_soil_static_friction = 0.3;
  hi.soil_soil_static_friction = 0.9;
  // positive in our engine (see the header comment), unlike the paper's PB
  expect_growth(run_level(lo, 4, HeapEstimator::envelope), run_level(hi, 4, HeapEstimator::envelope), 2.0);
}

}  // namespace
}  // namespace soilcal::core
