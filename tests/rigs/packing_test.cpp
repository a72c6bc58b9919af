// Rain packing and settling: non-overlapping, inside the region, on target, and seeded.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/rigs/aor_rig.hpp"
#include "core/rigs/packing.hpp"
#include "core/rigs/soil_parameters.hpp"

namespace soilcal::core {
namespace {

RainSpec cylinder_spec() {
  RainSpec s;
  s.region = CylinderRegion{0.0, 0.0, 0.03, 0.0};
  s.sizes = {{1.5e-3, 2e-3, 2.5e-3}, {1.0, 2.0, 1.0}, false};
  s.fill_height_m = 0.04;
  s.max_height_m = 0.5;
  return s;
}

TEST(RainPack, NonOverlappingInsideTheRegionAndOnTarget) {
  const RainSpec s = cylinder_spec();
  const RainPacking p = rain_pack(s, 5);
  const double vol = 4.0 / 3.0 * std::numbers::pi * s.sizes.mean_cubed_radius_m3();
  const double target = std::numbers::pi * 0.03 * 0.03 * 0.04 * s.solid_fraction_estimate / vol;
  EXPECT_NEAR(static_cast<double>(p.positions_m.size()), target, 1.0);
  EXPECT_GT(p.layers, 3u);
  for (std::size_t i = 0; i < p.positions_m.size(); ++i) {
    const Vec3& x = p.positions_m[i];
    EXPECT_LE(std::hypot(x.x, x.y) + p.radii_m[i], 0.03 + 1e-12);
    EXPECT_GE(x.z - p.radii_m[i], 0.0);
    for (std::size_t j = 0; j < i; ++j)
      ASSERT_GE(norm(x - p.positions_m[j]), p.radii_m[i] + p.radii_m[j]) << i << " " << j;
  }
  // all three sizes drawn in about the 1 : 2 : 1 number ratio
  int n_mid = 0;
  for (double r : p.radii_m) n_mid += r == 2e-3;
  EXPECT_NEAR(static_cast<double>(n_mid) / static_cast<double>(p.radii_m.size()), 0.5, 0.07);
}

TEST(RainPack, MassTargetAndBoxRegion) {
  RainSpec s;
  s.region = BoxRegion{{-0.02, -0.01, 0.0}, {0.02, 0.01, 0.1}};
  s.sizes = {{1e-3, 2e-3}, {0.5, 0.5}, true};  // by mass: 8x more small ones by number
  s.mass_kg = 0.01;
  s.density_kg_m3 = 2650.0;
  const RainPacking p = rain_pack(s, 1);
  EXPECT_GE(p.mass_kg, 0.01);
  EXPECT_LT(p.mass_kg, 0.01 + 2650.0 * 4.0 / 3.0 * std::numbers::pi * 8e-9);
  double small_mass = 0.0;
  for (std::size_t i = 0; i < p.radii_m.size(); ++i) {
    EXPECT_LE(std::abs(p.positions_m[i].x) + p.radii_m[i], 0.02 + 1e-12);
    EXPECT_LE(std::abs(p.positions_m[i].y) + p.radii_m[i], 0.01 + 1e-12);
    if (p.radii_m[i] == 1e-3) small_mass += 2650.0 * 4.0 / 3.0 * std::numbers::pi * 1e-9;
  }
  EXPECT_NEAR(small_mass / p.mass_kg, 0.5, 0.1);
}

TEST(RainPack, SameSeedSamePackingDifferentSeedsDiffer) {
  const RainSpec s = cylinder_spec();
  const RainPacking a = rain_pack(s, 42), b = rain_pack(s, 42), c = rain_pack(s, 43);
  ASSERT_EQ(a.positions_m.size(), b.positions_m.size());
  for (std::size_t i = 0; i < a.positions_m.size(); ++i) {
    EXPECT_EQ(a.positions_m[i], b.positions_m[i]);
    EXPECT_EQ(a.radii_m[i], b.radii_m[i]);
  }
  std::size_t same = 0;
  for (std::size_t i = 0; i < std::min(a.positions_m.size(), c.positions_m.size()); ++i)
    same += a.positions_m[i] == c.positions_m[i];
  EXPECT_EQ(same, 0u);
}

TEST(RainPack, BadSpecsNameTheField) {
  RainSpec s = cylinder_spec();
  s.layer_area_fraction = 0.9;
  try {
    rain_pack(s, 1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rain.layer_area_fraction = 0.9"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(0, 0.54]"), std::string::npos) << e.what();
  }
  s = cylinder_spec();
  s.sizes.weights = {1.0};
  EXPECT_THROW(rain_pack(s, 1), std::invalid_argument);
  s = cylinder_spec();
  s.max_height_m = 0.05;  // the column would not fit
  EXPECT_THROW(rain_pack(s, 1), std::invalid_argument);
}

// Settles a small cohesive packing in a steel cup twice with one seed, once with another.
std::vector<Vec3> settled(std::uint64_t seed, SettleOutcome& out) {
  RainSpec s = cylinder_spec();
  s.region = CylinderRegion{0.0, 0.0, 0.015, 0.0};
  s.fill_height_m = 0.02;
  const RainPacking p = rain_pack(s, seed);
  const SoilParameters params = pb_center();
  const RigContactSetup c = rig_contacts(params, 1.0, RollingChoice::epsd);
  WorldSettings ws;
  ws.models = c.models;
  ws.time_step_s = rig_time_step_s(soil_material(params), c.soil_soil, 1.5e-3, 0.25);
  World w(ws);
  const MaterialId soil = w.add_material(soil_material(params)), steel = w.add_material(steel_65mn());
  w.set_pair_properties(soil, soil, c.soil_soil);
  w.set_pair_properties(soil, steel, c.soil_steel);
  w.add_wall("floor", PlaneWall{{0, 0, 0}, {0, 0, 1}}, steel);
  w.add_wall("cup", CylinderWall{{0, 0, 0.1}, {0, 0, 1}, 0.015, 0.1}, steel);
  std::vector<ParticleId> ids;
  for (std::size_t i = 0; i < p.positions_m.size(); ++i) {
    SphereSpec sp;
    sp.position_m = p.positions_m[i];
    sp.radius_m = p.radii_m[i];
    sp.material = soil;
    ids.push_back(w.add_sphere(sp));
  }
  w.initialize();
  SettleCriterion crit;
  crit.ke_per_particle_J = 1e-9;  // ~5 mm/s for the mean particle
  crit.min_time_s = 0.1;
  crit.max_time_s = 0.6;
  out = settle(w, ids, crit, {}, "settling", 0.0, 1.0);
  std::vector<Vec3> x;
  for (ParticleId id : ids) x.push_back(w.position_m(id));
  return x;
}

TEST(Settle, ReachesTheThresholdAndIsBitwiseReproducible) {
  SettleOutcome o1, o2, o3;
  const std::vector<Vec3> a = settled(7, o1), b = settled(7, o2), c = settled(8, o3);
  EXPECT_TRUE(o1.settled);
  EXPECT_LT(o1.ke_per_particle_J, 1e-9);
  EXPECT_LT(o1.time_s, 0.6);
  EXPECT_GT(a.size(), 100u);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;  // bit for bit
  EXPECT_EQ(o1.time_s, o2.time_s);
  double mean_a = 0, mean_c = 0, moved = 0;
  for (const Vec3& x : a) mean_a += x.z / static_cast<double>(a.size());
  for (const Vec3& x : c) mean_c += x.z / static_cast<double>(c.size());
  for (std::size_t i = 0; i < std::min(a.size(), c.size()); ++i) moved += norm(a[i] - c[i]);
  EXPECT_GT(moved / static_cast<double>(a.size()), 1e-3);  // distinct packings ...
  EXPECT_NEAR(mean_a, mean_c, 0.1 * mean_a);               // ... of about the same height
}

}  // namespace
}  // namespace soilcal::core
