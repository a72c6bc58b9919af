// The settle benchmark scene at a small size: it runs clean and ends in the column state the
// peers reach (n^2 columns of n spheres: n^2 (n - 1) pair contacts, n^2 floor contacts).
#include <gtest/gtest.h>

#include "core/scenes/settle_scene.hpp"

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

}  // namespace
}  // namespace soilcal::core
