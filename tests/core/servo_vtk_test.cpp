// Servo (force-controlled) plate and VTK output.
#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>

#include "core/vtk_writer.hpp"
#include "core/world.hpp"

namespace soilcal::core {
namespace {

// a 3 x 3 x 3 bed of 1 mm spheres in a 9 mm box
void bed(World& w, MaterialId id) {
  const double half = 4.9e-3;
  w.add_open_box("box", {-half, -half, 0}, {half, half, 0.02}, id);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        w.add_sphere({{-2.6e-3 + i * 2.6e-3 + 1e-5 * k, -2.6e-3 + j * 2.6e-3, 1.2e-3 + k * 2.3e-3}, 1e-3, id});
}

TEST(ServoWall, HoldsTargetForceOnABed) {
  World w{WorldSettings{}};
  const MaterialId id = w.add_material({"soil", 1e8, 0.3, 2650.0});
  PairProperties p;
  p.restitution = 0.3;
  p.sliding_friction = 0.5;
  p.rolling_friction = 0.1;
  w.set_pair_properties(id, id, p);
  bed(w, id);
  const double target = 0.02;
  const WallId lid = w.add_wall("lid", PlaneWall{{0, 0, 9e-3}, {0, 0, -1}}, id);
  // gain: servo time 1/(gain k_bed) ~ 3 ms, above the bed's ~1 ms oscillation period
  w.set_wall_servo(lid, ServoControl{target, 0.05, 0.02});
  w.initialize();
  ASSERT_TRUE(w.advance(0.5)) << w.error()->message;
  double weight = 0.0;
  for (ParticleId i = 0; i < w.particle_count(); ++i) weight += w.mass_kg(i) * 9.81;
  const double measured = w.wall_force_N(lid).z;  // particles push the lid up (+z)
  const double floor = -w.wall_force_N(0).z;
  std::printf("servo: lid force %.5e N (target %.5e), floor %.5e N (target + weight %.5e)\n", measured, target,
              floor, target + weight);
  EXPECT_NEAR(measured / target, 1.0, 0.02);
  EXPECT_NEAR(floor / (target + weight), 1.0, 0.03);
}

TEST(ServoWall, CylinderServoRefused) {
  World w{WorldSettings{}};
  const MaterialId id = w.add_material({"soil", 1e8, 0.3, 2650.0});
  w.set_pair_properties(id, id, PairProperties{});
  const WallId c = w.add_wall("tube", CylinderWall{{0, 0, 0}, {0, 0, 1}, 0.01, 0.01}, id);
  w.set_wall_servo(c, ServoControl{1.0, 1.0, 1.0});
  w.add_sphere({{0, 0, 0}, 1e-3, id});
  EXPECT_THROW(w.initialize(), std::invalid_argument);
}

TEST(Vtk, ParticlesAndWallsAreLegacyPolydata) {
  World w{WorldSettings{}};
  const MaterialId id = w.add_material({"soil", 1e8, 0.3, 2650.0});
  w.set_pair_properties(id, id, PairProperties{});
  w.add_wall("floor", PlaneWall{}, id);
  w.add_wall("tube", CylinderWall{{0, 0, 0}, {0, 0, 1}, 0.01, 0.01}, id);
  w.add_sphere({{0, 0, 2e-3}, 1e-3, id});
  const TemplateId t = w.add_clump_template({"pair", {{{0, 0, 0}, 1e-3}, {{1e-3, 0, 0}, 1e-3}}});
  w.add_clump({.shape = t, .position_m = {0, 0, 5e-3}, .material = id});
  w.initialize();
  std::ostringstream p, q;
  write_particles_vtk(p, w);
  write_walls_vtk(q, w, 0.05, 16);
  const std::string ps = p.str(), qs = q.str();
  EXPECT_EQ(ps.rfind("# vtk DataFile Version 3.0", 0), 0u);
  EXPECT_NE(ps.find("POINTS 3 double"), std::string::npos);
  EXPECT_NE(ps.find("SCALARS clump_id int 1"), std::string::npos);
  EXPECT_NE(ps.find("\n-1\n0\n0\n"), std::string::npos);  // free sphere, then the clump's two
  EXPECT_NE(qs.find("POLYGONS 17 85"), std::string::npos);  // 1 plane quad + 16 cylinder quads
}

}  // namespace
}  // namespace soilcal::core
