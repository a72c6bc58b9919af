// The API walk-through of core/README.md, compiled and run so the guide cannot rot.
#include <gtest/gtest.h>

#include "core/shape.hpp"
#include "core/vtk_writer.hpp"
#include "core/world.hpp"

#include <sstream>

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

TEST(ReadmeExample, ClumpsServoVtk) {
  World world{WorldSettings{}};
  const MaterialId soil = world.add_material({"soil", 8.4e7, 0.4, 2650.0});
  world.set_pair_properties(soil, soil, {.restitution = 0.2, .sliding_friction = 0.7, .rolling_friction = 0.15});
  const TemplateId ell = world.add_clump_template(ellipsoid_template(2e-3, 1.5e-3, 1e-3, 30));
  const TemplateId cone = world.add_clump_template(cone_template(4e-3, 1.5e-3, 6));
  const TemplateId mine = world.add_clump_template({"pair", {{{0, 0, 0}, 1e-3}, {{1.2e-3, 0, 0}, 1e-3}}});
  const ClumpId c = world.add_clump({.shape = ell, .position_m = {0, 0, 0.01},
                                     .orientation = axis_angle({1, 0, 0}, 0.3), .material = soil,
                                     .scale = 1.2});
  world.add_clump({.shape = cone, .position_m = {0.006, 0, 0.01}, .material = soil});
  world.add_clump({.shape = mine, .position_m = {-0.006, 0, 0.01}, .material = soil});
  world.add_open_box("box", {-0.01, -0.01, 0}, {0.01, 0.01, 0.03}, soil);
  const WallId lid = world.add_wall("lid", PlaneWall{{0, 0, 0.02}, {0, 0, -1}}, soil);
  world.set_wall_servo(lid, ServoControl{0.01, 0.05, 0.05});
  world.initialize();
  ASSERT_TRUE(world.advance(0.1)) << world.error()->message;
  EXPECT_EQ(world.clump_count(), 3u);
  EXPECT_LT(world.clump_position_m(c).z, 0.01);
  EXPECT_GT(world.clump_mass_kg(c), 0.0);
  EXPECT_EQ(world.clump_of(world.clump_spheres(c)[0]), c);
  std::ostringstream vtk;
  write_particles_vtk(vtk, world);
  write_walls_vtk(vtk, world);
  EXPECT_GT(vtk.str().size(), 100u);
}

}  // namespace
}  // namespace soilcal::core
