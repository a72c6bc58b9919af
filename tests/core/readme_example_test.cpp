// The API walk-through of core/README.md, compiled and run so the guide cannot rot.
#include <gtest/gtest.h>

#include "core/world.hpp"

namespace soilcal::core {
namespace {

TEST(ReadmeExample, BuildRunRead) {
  WorldSettings settings;
  settings.gravity_m_s2 = {0, 0, -9.81};
  settings.models.normal = NormalModel::jkr;
  settings.models.jkr_variant = JkrVariant::edem;
  settings.models.rolling = RollingModel::constant_torque;
  settings.time_step_fraction = 0.2;
  World world(settings);

  const MaterialId soil = world.add_material({"soil", 8.4e7, 0.4, 2650.0});
  const MaterialId steel = world.add_material({"65Mn", 2.1e11, 0.3, 7850.0});
  world.set_pair_properties(soil, soil, {.restitution = 0.2, .sliding_friction = 0.734,
                                         .rolling_friction = 0.151, .surface_energy_J_m2 = 0.33});
  world.set_pair_properties(soil, steel, {.restitution = 0.2, .sliding_friction = 0.6,
                                          .rolling_friction = 0.2});

  const ParticleId p = world.add_sphere({.position_m = {0, 0, 0.01}, .radius_m = 1e-3, .material = soil});
  const WallId floor = world.add_wall("floor", PlaneWall{{0, 0, 0}, {0, 0, 1}}, steel);
  const WallId tube = world.add_wall("tube", CylinderWall{{0, 0, 0.05}, {0, 0, 1}, 0.02, 0.05}, steel,
                                     /*velocity_m_s=*/{0, 0, 0.01});
  world.add_open_box("box", {-0.05, -0.05, 0}, {0.05, 0.05, 0.1}, steel);
  world.initialize();

  ASSERT_TRUE(world.advance(0.1)) << world.error()->message;
  EXPECT_TRUE(world.step());
  // after 0.1 s of free fall from 1 cm the sphere is on the floor, held by it (and JKR)
  EXPECT_NEAR(world.position_m(p).z, 1e-3, 1e-5);
  EXPECT_LT(world.wall_force_N(floor).z, 0.0);
  EXPECT_EQ(world.wall_torque_Nm(tube).z, 0.0);
  EXPECT_GE(world.contact_count(), 1u);
  EXPECT_GT(world.energy().translational_J, -1.0);
}

}  // namespace
}  // namespace soilcal::core
