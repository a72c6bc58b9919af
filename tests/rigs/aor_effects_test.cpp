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
#include <vector>

#include "core/rigs/presets.hpp"

namespace soilcal::core {
namespace {

struct Level {
  double mean = 0.0, min = 1e9, max = -1e9;
};

Level run_level(const SoilParameters& p, const std::vector<std::uint64_t>& seeds) {
  Level l;
  for (std::uint64_t s : seeds) {
    const AorResult r = run_aor(aor_preset(Preset::quick), p, s);
    EXPECT_TRUE(r.ok) << r.error;
    l.mean += r.aor_deg / static_cast<double>(seeds.size());
    l.min = std::min(l.min, r.aor_deg);
    l.max = std::max(l.max, r.aor_deg);
  }
  return l;
}

// the effect must exceed the larger within-level range of the replicates
void expect_growth(const Level& lo, const Level& hi) {
  const double spread = std::max(lo.max - lo.min, hi.max - hi.min);
  EXPECT_GT(hi.mean - lo.mean, spread) << "low " << lo.mean << " [" << lo.min << ", " << lo.max << "], high " << hi.mean
                                       << " [" << hi.min << ", " << hi.max << "]";
  ::testing::Test::RecordProperty("low_mean_deg", std::to_string(lo.mean));
  ::testing::Test::RecordProperty("high_mean_deg", std::to_string(hi.mean));
}

SoilParameters cohesionless() {
  SoilParameters p = pb_center();
  p.jkr_surface_energy_J_m2 = 0.0;
  return p;
}

TEST(AorEffects, RollingFrictionRaisesTheAngle) {
  SoilParameters lo = cohesionless(), hi = cohesionless();
  lo.soil_soil_rolling_friction = 0.1;
  hi.soil_soil_rolling_friction = 0.3;
  expect_growth(run_level(lo, {1, 2}), run_level(hi, {1, 2}));
}

TEST(AorEffects, SurfaceEnergyRaisesTheAngleAndBracketsTheTarget) {
  const Level lo = run_level(at_pb_level(pb_center(), "I", -1.0), {1, 2});
  const Level hi = run_level(at_pb_level(pb_center(), "I", 1.0), {1, 2});
  expect_growth(lo, hi);
  // 44.32 deg lies between two points inside the PB box: reachable by continuity in gamma
  EXPECT_LT(lo.max, 44.32);
  EXPECT_GT(hi.min, 44.32);
}

TEST(AorEffects, TargetReachedNearTable6SurfaceEnergy) {
  // gamma = 0.325 J/m^2 (I at -0.5 coded, close to Table 6's 0.33), the rest at the PB centre
  const Level l = run_level(at_pb_level(pb_center(), "I", -0.5), {1, 2});
  EXPECT_NEAR(l.mean, 44.32, 4.0) << "[" << l.min << ", " << l.max << "]";
}

TEST(AorEffects, SlidingFrictionEffectOnCohesionlessSpheres) {
  SoilParameters lo = cohesionless(), hi = cohesionless();
  lo.soil_soil_static_friction = 0.3;
  hi.soil_soil_static_friction = 0.9;
  const Level l = run_level(lo, {1, 2}), h = run_level(hi, {1, 2});
  // positive in our engine (see the header comment), unlike the paper's PB
  EXPECT_GT(h.mean - l.mean, 2.0) << l.mean << " -> " << h.mean;
  RecordProperty("effect_deg", std::to_string(h.mean - l.mean));
}

}  // namespace
}  // namespace soilcal::core
