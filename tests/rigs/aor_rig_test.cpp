// The AoR rig on the quick preset: reproducible, reports progress, can be cancelled, turns a
// diverging run into an error result, and refuses bad specs before simulating.
#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <vector>

#include "core/rigs/aor_rig.hpp"
#include "core/rigs/presets.hpp"

namespace soilcal::core {
namespace {

TEST(AorRig, SameSeedSameResult) {
  const AorSpec spec = aor_preset(Preset::quick);
  const SoilParameters params = pb_center();
  const AorResult a = run_aor(spec, params, 7), b = run_aor(spec, params, 7);
  ASSERT_TRUE(a.ok) << a.error;
  ASSERT_TRUE(b.ok) << b.error;
  EXPECT_EQ(a.aor_deg, b.aor_deg);  // bit for bit
  EXPECT_EQ(a.steps, b.steps);
  ASSERT_EQ(a.positions_m.size(), b.positions_m.size());
  for (std::size_t i = 0; i < a.positions_m.size(); ++i) ASSERT_EQ(a.positions_m[i], b.positions_m[i]) << i;
  // a sane heap from a sane run
  EXPECT_TRUE(a.fill_settled);
  EXPECT_TRUE(a.final_settled);
  EXPECT_EQ(a.sectors_deg.size(), 8u);
  EXPECT_GT(a.aor_deg, 20.0);
  EXPECT_LT(a.aor_deg, 75.0);
  EXPECT_GT(a.heap_height_m, 0.03);
  EXPECT_GT(a.base_radius_m, 0.04);  // wider than the cylinder
  EXPECT_GT(a.particles, 500u);
  EXPECT_LT(a.particles, 3000u);
  EXPECT_GT(a.lift_time_s, 0.5);     // lifted at 0.1 m/s past the heap top
  EXPECT_NEAR(a.sim_time_s, a.fill_time_s + a.lift_time_s + a.settle_time_s, 1e-3);
}

TEST(AorRig, ProgressPhasesAndCancel) {
  std::vector<std::string> phases;
  std::vector<double> fractions;
  std::atomic<bool> cancel{false};
  RunControl control;
  control.cancel = &cancel;
  control.progress = [&](std::string_view phase, double f) {
    if (phases.empty() || phases.back() != phase) phases.emplace_back(phase);
    fractions.push_back(f);
    if (phase == "lifting") cancel = true;  // stop as soon as lifting starts
  };
  std::vector<std::string> snapshots;
  std::size_t snapshot_particles = 0;
  control.snapshot = [&](std::string_view phase, const World& w) {
    snapshots.emplace_back(phase);
    snapshot_particles = w.particle_count();
  };
  const AorResult r = run_aor(aor_preset(Preset::quick), pb_center(), 1, control);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.cancelled);
  EXPECT_EQ(r.error, "cancelled");
  ASSERT_EQ(phases.size(), 2u);
  EXPECT_EQ(phases[0], "filling");
  EXPECT_EQ(phases[1], "lifting");
  for (std::size_t i = 1; i < fractions.size(); ++i) EXPECT_GE(fractions[i], fractions[i - 1]);
  EXPECT_LT(r.lift_time_s, 0.01);
  ASSERT_EQ(snapshots.size(), 1u);  // the end of filling, before the cancel
  EXPECT_EQ(snapshots[0], "filling");
  EXPECT_EQ(snapshot_particles, r.particles);
}

TEST(AorRig, DivergingRunIsAnErrorResult) {
  AorSpec spec = aor_preset(Preset::quick);
  spec.max_speed_m_s = 0.2;  // the rain exceeds it within a few hundredths of a second
  const AorResult r = run_aor(spec, pb_center(), 1);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.cancelled);
  EXPECT_NE(r.error.find("exceeds max_speed_m_s"), std::string::npos) << r.error;
  EXPECT_LT(r.sim_time_s, 0.3);
}

TEST(AorRig, BadInputIsRefusedBeforeRunning) {
  AorSpec spec = aor_preset(Preset::quick);
  spec.lift_speed_m_s = 0.0;
  try {
    run_aor(spec, SoilParameters{}, 1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("aor.lift_speed_m_s = 0"), std::string::npos) << e.what();
  }
  SoilParameters p;
  p.soil_soil_rolling_friction = -0.1;
  EXPECT_THROW(run_aor(aor_preset(Preset::quick), p, 1), std::invalid_argument);
}

}  // namespace
}  // namespace soilcal::core
