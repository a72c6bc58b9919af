// The AoR rig on the quick preset: reproducible, reports progress, can be cancelled, turns a
// diverging run into an error result, and refuses bad specs before simulating.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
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
  EXPECT_FALSE(a.column_stands);
  EXPECT_LT(a.heap_height_m, 0.7 * a.fill_height_m);
  EXPECT_GT(a.particles, 500u);
  EXPECT_LT(a.particles, 3000u);
  EXPECT_GT(a.lift_time_s, 0.5);  // lifted at 0.1 m/s past the heap top
  EXPECT_NEAR(a.sim_time_s, a.fill_time_s + a.lift_time_s + a.settle_time_s, 1e-3);
  // every heap estimator reads the heap (issue 14), the same for the same seed
  ASSERT_EQ(a.estimates.size(), all_heap_estimators.size());
  EXPECT_EQ(a.estimates[0].deg, a.aor_deg);
  for (std::size_t k = 0; k < a.estimates.size(); ++k) {
    const std::string name(heap_estimator_name(a.estimates[k].estimator));
    ASSERT_TRUE(a.estimates[k].deg) << name;
    EXPECT_GT(*a.estimates[k].deg, 20.0) << name;
    EXPECT_LT(*a.estimates[k].deg, 75.0) << name;
    EXPECT_EQ(a.estimates[k].deg, b.estimates[k].deg) << name;
  }
}

// A column that does not collapse is flagged, not read as an angle of repose (issue 14): Liu et al.
// 2023's PB run 5 (gamma 1 J/m^2, soil-soil friction 0.3, rolling 0.3) on the quick preset, whose
// surface energy ~ R^2 stands the column (the paper's heap: 49.7 deg).
TEST(AorRig, AColumnThatStandsIsFlagged) {
  SoilParameters p;
  p.poisson_ratio = 0.3;
  p.shear_modulus_Pa = 1e6;
  p.soil_soil_restitution = p.soil_steel_restitution = 0.3;
  p.soil_soil_static_friction = p.soil_steel_static_friction = 0.3;
  p.soil_soil_rolling_friction = p.soil_steel_rolling_friction = 0.3;
  p.jkr_surface_energy_J_m2 = 1.0;
  const AorResult r = run_aor(aor_preset(Preset::quick), p, 1);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_TRUE(r.column_stands) << "heap " << r.heap_height_m << " m of a " << r.fill_height_m << " m fill";
  EXPECT_GE(r.heap_height_m, kStandingColumnFraction * r.fill_height_m);
  EXPECT_GT(r.aor_deg, 80.0);
}

// EDEM's type A rolling (issue 14, part 4): a heap that flowed settles (kinetic energy below the
// criterion) and stays: 0.5 s more changes its angle by less than 0.5 deg and its kinetic energy
// stays below the criterion. Before the limiter acted on the step's torques the heap crept.
TEST(AorRig, TypeARollingHoldsTheHeapAtRest) {
  AorSpec spec = aor_preset(Preset::quick);
  spec.rolling = RollingChoice::constant_torque;
  spec.rest_check_s = 0.5;
  spec.response = HeapEstimator::envelope;  // the standard preset's reading of the heap
  // cohesionless (gamma = 0, the rest at the PB centre): the column collapses into a flowing
  // heap (on quick, Table 6's scaled cohesion holds the column standing under type A)
  SoilParameters p = pb_center();
  p.jkr_surface_energy_J_m2 = 0.0;
  const AorResult r = run_aor(spec, p, 1);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_TRUE(r.rest_drift_deg);
  std::printf(
      "type A heap: %.2f deg (%s), settled %d after %.2f s, KE %.2e J; after 0.5 s more: drift %+.3f deg, KE %.2e J\n",
      *r.response_deg, std::string(heap_estimator_name(r.response)).c_str(), r.final_settled ? 1 : 0, r.settle_time_s,
      r.final_ke_per_particle_J, *r.rest_drift_deg, r.rest_check_ke_per_particle_J);
  EXPECT_TRUE(r.final_settled);
  EXPECT_LT(std::abs(*r.rest_drift_deg), 0.5);
  EXPECT_LT(r.rest_check_ke_per_particle_J, spec.final_settle.ke_per_particle_J);
  EXPECT_GT(*r.response_deg, 15.0);
  EXPECT_LT(*r.response_deg, 75.0);
  // the same heap with EPSD rolling, for the record (the rigs' default)
  spec.rolling = RollingChoice::epsd;
  const AorResult e = run_aor(spec, p, 1);
  ASSERT_TRUE(e.ok) << e.error;
  std::printf("EPSD heap: %.2f deg, settled %d after %.2f s; after 0.5 s more: drift %+.3f deg, KE %.2e J\n",
              *e.response_deg, e.final_settled ? 1 : 0, e.settle_time_s, *e.rest_drift_deg,
              e.rest_check_ke_per_particle_J);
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

// heap_measure takes clump spheres as spheres: a synthetic 35-degree cone whose surface is
// covered with randomly turned ellipsoid and cone clumps measures ~35 degrees.
TEST(HeapMeasureClumps, ConeOfClumpsMeasuresItsAngle) {
  const double angle = 35.0 * std::numbers::pi / 180.0, base = 0.06, r = 2e-3;
  std::mt19937_64 rng(5);
  World w;
  const MaterialId soil = w.add_material(soil_material(pb_center()));
  const TemplateId ell = w.add_clump_template(soil_shape_info(SoilShape::ellipsoid).unit);
  const TemplateId cone = w.add_clump_template(soil_shape_info(SoilShape::cone).unit);
  std::vector<Vec3> x;
  std::vector<double> rad;
  int k = 0;
  for (double rr = 0.0; rr < base; rr += 1.5 * r)
    for (int j = 0, n = std::max(1, static_cast<int>(2 * std::numbers::pi * rr / (1.5 * r))); j < n; ++j, ++k) {
      const double phi = 2 * std::numbers::pi * (j + 0.5 * (k % 2)) / n;
      const Vec3 c{rr * std::cos(phi), rr * std::sin(phi), (base - rr) * std::tan(angle)};
      const Quaternion q =
          normalized({uniform01(rng) - 0.5, uniform01(rng) - 0.5, uniform01(rng) - 0.5, uniform01(rng) - 0.5});
      const ClumpId id =
          w.add_clump({.shape = k % 2 ? ell : cone, .position_m = c, .orientation = q, .material = soil, .scale = r});
      for (ParticleId m : w.clump_spheres(id)) {
        x.push_back(w.position_m(m));
        rad.push_back(w.radius_m(m));
      }
    }
  HeapMeasureSpec spec;
  spec.bin_width_m = r;  // one body radius, as the rig sets it for clumps
  const HeapMeasurement m = measure_heap(x, rad, spec);
  std::printf("cone of %d clumps (%zu spheres): %.2f +- %.2f deg (silhouette %.2f), sectors %d\n", k, x.size(),
              m.aor_deg, m.aor_sd_deg, m.silhouette_deg, m.valid_sectors);
  EXPECT_EQ(m.valid_sectors, 8);
  EXPECT_NEAR(m.aor_deg, 35.0, 2.0);
  EXPECT_NEAR(m.silhouette_deg, 35.0, 2.5);
}

// The quick preset with the paper's three shapes (a third each): runs, settles, measures. The
// slowest rig test (~75 s CPU): the cones' small spheres need a ~3x shorter step and there are
// ~2.7 spheres per body. (A lower fill, 0.08 m, left a heap with no fittable sector.)
TEST(AorRigShapes, QuickPresetWithAClumpMixGivesAFiniteAngle) {
  const AorSpec spec = aor_preset(Preset::quick, shape_mix_from_name("mix"));
  const AorResult r = run_aor(spec, pb_center(), 1);
  std::printf(
      "quick preset, shape mix, PB centre, seed 1: ok %d, AoR %.2f +- %.2f deg (silhouette %.2f), %zu bodies "
      "(%zu clumps, %zu spheres), %llu steps of %.3g s, %.1f s wall, settled %d/%d\n",
      r.ok, r.aor_deg, r.aor_sd_deg, r.silhouette_deg, r.particles, r.clump_count, r.sphere_count,
      static_cast<unsigned long long>(r.steps), r.time_step_s, r.wall_s, r.fill_settled, r.final_settled);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_TRUE(std::isfinite(r.aor_deg));
  EXPECT_GT(r.aor_deg, 15.0);
  EXPECT_LT(r.aor_deg, 80.0);
  EXPECT_NEAR(static_cast<double>(r.clump_count), 2.0 / 3.0 * static_cast<double>(r.particles), 1.0);
  EXPECT_GT(r.sphere_count, r.particles + r.clump_count);  // clumps have 3-4 spheres
  EXPECT_EQ(r.positions_m.size(), r.sphere_count);
  // the same particle count and mass as the sphere preset (sizes are equivalent-volume radii)
  EXPECT_NEAR(static_cast<double>(r.particles), static_cast<double>(describe_aor(spec, pb_center()).particles), 1.0);
  EXPECT_NEAR(r.time_step_s, describe_aor(spec, pb_center()).time_step_s, 1e-15);
}

TEST(AorRigShapes, BadShapeMixIsRefused) {
  AorSpec spec = aor_preset(Preset::quick);
  spec.shapes = {0.5, 0.6, 0.0, false};
  try {
    run_aor(spec, pb_center(), 1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("aor.shapes fractions sum to 1.1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(shape_mix_from_name("blobs"), std::invalid_argument);
}

}  // namespace
}  // namespace soilcal::core
