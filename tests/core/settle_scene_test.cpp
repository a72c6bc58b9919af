// The settle benchmark scene at a small size: it runs clean and ends in the column state the
// peers reach (n^2 columns of n spheres: n^2 (n - 1) pair contacts, n^2 floor contacts). And the
// World's contact-steps counters, from which the scene reports its mean contact density.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/scenes/settle_scene.hpp"
#include "core/world.hpp"

namespace soilcal::core {
namespace {

TEST(SettleScene, SmallLatticeSettlesIntoColumns) {
  SettleOptions o;
  o.particles = 1000;  // 10^3
  o.steps = 12000;     // 0.12 s: the top layer has landed (free fall from 3 cm takes 0.08 s)
  const SettleResult r = run_settle(o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.particles, 1000u);
  EXPECT_EQ(r.steps, 12000u);
  EXPECT_EQ(r.pair_contacts, 900u);
  EXPECT_EQ(r.wall_contacts, 100u);
  EXPECT_GT(r.particle_steps_per_s, 0.0);
  // the columns form during the run: fewer contacts on average than at its end, but some
  EXPECT_GT(r.mean_pair_contacts_per_particle, 0.0);
  EXPECT_LT(r.mean_pair_contacts_per_particle, 0.9);
  EXPECT_GT(r.mean_wall_contacts_per_particle, 0.0);
  EXPECT_LT(r.mean_wall_contacts_per_particle, 0.1);
}

// The contact-steps counters sum each step's contacts: a sphere dropped on a sphere that sits on
// the floor touches it only after its fall.
TEST(SettleScene, TheContactStepsSumEachStepsContacts) {
  WorldSettings settings;
  settings.gravity_m_s2 = {0, 0, -9.81};
  World w(settings);
  const MaterialId soil = w.add_material({"soil", 8.4e7, 0.4, 2650.0});
  w.set_pair_properties(soil, soil, {.restitution = 0.2, .sliding_friction = 0.5});
  w.add_sphere({.position_m = {0, 0, 0.999e-3}, .radius_m = 1e-3, .material = soil});
  w.add_sphere({.position_m = {0, 0, 3.2e-3}, .radius_m = 1e-3, .material = soil});
  w.add_wall("floor", PlaneWall{{0, 0, 0}, {0, 0, 1}}, soil);
  w.initialize();
  std::uint64_t pairs = 0, walls = 0, steps_apart = 0;
  for (int k = 0; k < 3000; ++k) {
    ASSERT_TRUE(w.step());
    pairs += w.pair_contact_count();
    walls += w.wall_contact_count();
    steps_apart += w.pair_contact_count() == 0 ? 1 : 0;
  }
  EXPECT_EQ(w.pair_contact_steps(), pairs);
  EXPECT_EQ(w.wall_contact_steps(), walls);
  EXPECT_GT(steps_apart, 0u);
  EXPECT_GT(pairs, 0u);
  EXPECT_GT(walls, 0u);
}

TEST(SettleScene, JkrAndDenseVariantsRunClean) {
  SettleOptions o;
  o.particles = 512;
  o.steps = 3000;
  o.jkr = true;
  o.dense = true;
  const SettleResult r = run_settle(o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_GT(r.contacts, 0u);
  SettleOptions bad;
  bad.particles = 0;
  EXPECT_THROW(run_settle(bad), std::invalid_argument);
}

// The geometry the LIGGGHTS peer reads (bench/settle_main.cpp --write-data): the default box,
// every lattice site once, the dense jitter within +-0.08 mm of its site and fixed by the seed.
TEST(SettleScene, TheDensePackingIsTheJitteredLatticeOfItsSeed) {
  SettleOptions o;
  const SettleGeometry lattice = settle_geometry(o);
  ASSERT_EQ(lattice.centres_m.size(), 29791u);
  EXPECT_DOUBLE_EQ(lattice.half_box_m, 0.05);
  o.dense = true;
  const SettleGeometry dense = settle_geometry(o);
  ASSERT_EQ(dense.centres_m.size(), lattice.centres_m.size());
  double largest = 0.0, moved = 0.0;
  for (std::size_t k = 0; k < dense.centres_m.size(); ++k) {
    const Vec3 d = dense.centres_m[k] - lattice.centres_m[k];
    largest = std::max({largest, std::abs(d.x), std::abs(d.y), std::abs(d.z)});
    moved += std::abs(d.x);
  }
  EXPECT_LE(largest, 0.08e-3);
  EXPECT_GT(moved / dense.centres_m.size(), 0.02e-3);  // uniform on +-0.08 mm: mean |dx| 0.04 mm
  EXPECT_EQ(settle_geometry(o).centres_m[123].x, dense.centres_m[123].x);
  o.seed = 2;
  EXPECT_NE(settle_geometry(o).centres_m[123].x, dense.centres_m[123].x);
}

}  // namespace
}  // namespace soilcal::core
