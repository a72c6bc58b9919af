// Clumps: union mass properties, templates, torque-free rotation and sliding onset.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/shape.hpp"
#include "core/world.hpp"

namespace soilcal::core {
namespace {

constexpr double pi = std::numbers::pi;

TEST(UnionMassProperties, SphereAndOverlappingPairMatchClosedForms) {
  const double r = 1e-3;
  const MassProperties one = union_mass_properties(sphere_template(r).spheres);
  const double v1 = 4.0 / 3.0 * pi * r * r * r;
  EXPECT_NEAR(one.volume_m3 / v1, 1.0, 0.005);
  for (double m : one.principal_m5) EXPECT_NEAR(m / (0.4 * v1 * r * r), 1.0, 0.005);
  // two spheres at distance d: union = 2 V - lens, lens = pi (4r + d)(2r - d)^2 / 12
  const double d = 1e-3;
  const MassProperties two = union_mass_properties({{{0, 0, 0}, r}, {{d, 0, 0}, r}});
  const double lens = pi * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12;
  std::printf("union of two spheres: volume %.6e m^3, closed form %.6e, sum of spheres %.6e\n", two.volume_m3,
              2 * v1 - lens, 2 * v1);
  EXPECT_NEAR(two.volume_m3 / (2 * v1 - lens), 1.0, 0.005);
  EXPECT_NEAR(two.center_m.x, d / 2, 1e-3 * r);
}

TEST(ClumpTemplates, DenseEllipsoidInertiaWithin2PercentOfAnalytic) {
  const double a = 2e-3, b = 1.5e-3, c = 1e-3;
  const ClumpTemplate t = ellipsoid_template(a, b, c, 400);
  const MassProperties m = union_mass_properties(t.spheres, 160);
  // the analytic ellipsoid of the same volume: semi-axes scaled by s
  const double s = std::cbrt(m.volume_m3 / (4.0 / 3.0 * pi * a * b * c));
  double expected[3] = {m.volume_m3 * (b * b + c * c) * s * s / 5, m.volume_m3 * (a * a + c * c) * s * s / 5,
                        m.volume_m3 * (a * a + b * b) * s * s / 5};
  std::sort(expected, expected + 3);
  std::printf("ellipsoid clump: %zu spheres, volume / ellipsoid volume %.4f\n", t.spheres.size(), s * s * s);
  for (int k = 0; k < 3; ++k) {
    std::printf("  principal %d: %.6e vs analytic %.6e (ratio %.4f)\n", k, m.principal_m5[k], expected[k],
                m.principal_m5[k] / expected[k]);
    EXPECT_NEAR(m.principal_m5[k] / expected[k], 1.0, 0.02);
  }
  EXPECT_GT(s * s * s, 0.9);  // densely filled
}

TEST(ClumpTemplates, ConeSpheresInsideAndOnAxis) {
  const ClumpTemplate t = cone_template(4e-3, 1.5e-3, 6);
  ASSERT_EQ(t.spheres.size(), 6u);
  const MassProperties m = union_mass_properties(t.spheres);
  EXPECT_NEAR(m.center_m.x, 0.0, 1e-3 * 1.5e-3);  // voxel grid alignment
  EXPECT_LT(m.volume_m3, pi * 1.5e-3 * 1.5e-3 * 4e-3 / 3);  // inscribed in the cone
  EXPECT_LT(m.center_m.z, 2e-3);                            // heavier towards the base
}

// Symmetric top (two overlapping equal spheres): without torque the body-frame spin precesses
// about the symmetry axis at Omega = (I_s - I_t) / I_t * omega_s (Euler's equations).
TEST(ClumpRotation, TorqueFreePrecessionRateEnergyAndMomentum) {
  WorldSettings s;
  s.gravity_m_s2 = {};
  s.models.rolling = RollingModel::none;
  s.time_step_fraction = 0.5;
  World w(s);
  const MaterialId id = w.add_material({"soil", 1e8, 0.3, 2650.0});
  w.set_pair_properties(id, id, PairProperties{});
  const TemplateId dumbbell = w.add_clump_template({"dumbbell", {{{0, 0, 0}, 1e-3}, {{1.2e-3, 0, 0}, 1e-3}}});
  const ClumpId c = w.add_clump({.shape = dumbbell, .position_m = {0, 0, 0}, .material = id,
                                 .angular_velocity_rad_s = {30.0, 40.0, 0.0}});
  w.initialize();
  const Vec3 inertia = w.clump_principal_inertia_kg_m2(c);  // ascending: x is the symmetry axis
  EXPECT_NEAR(inertia.y / inertia.z, 1.0, 0.01);
  const double it = 0.5 * (inertia.y + inertia.z);
  auto body_spin = [&] { return rotate_inverse(w.clump_orientation(c), w.clump_angular_velocity_rad_s(c)); };
  const Vec3 w0 = body_spin();
  const double omega_precession = (inertia.x - it) / it * w0.x;
  const double e0 = w.energy().total_J();
  const Vec3 l0 = w.clump_angular_momentum(c);
  double phase = 0.0, last = std::atan2(w0.z, w0.y), worst_energy = 0.0;
  const int steps = 20000;
  for (int k = 0; k < steps; ++k) {
    ASSERT_TRUE(w.step());
    const Vec3 wb = body_spin();
    const double a = std::atan2(wb.z, wb.y);
    double da = a - last;
    if (da > pi) da -= 2 * pi;
    if (da < -pi) da += 2 * pi;
    phase += da;
    last = a;
    worst_energy = std::max(worst_energy, std::abs(w.energy().total_J() - e0) / e0);
  }
  const double t = steps * w.time_step_s();
  std::printf("precession: measured %.6f rad/s, Euler %.6f rad/s; energy drift %.2e; |dL| %.2e\n",
              phase / t, omega_precession, worst_energy, norm(w.clump_angular_momentum(c) - l0));
  EXPECT_NEAR(std::abs(phase / t) / std::abs(omega_precession), 1.0, 0.01);
  EXPECT_LT(worst_energy, 1e-6);
  EXPECT_LT(norm(w.clump_angular_momentum(c) - l0), 1e-12 * norm(l0));
}

TEST(ClumpRotation, AsymmetricBodyTumblesConservingEnergy) {
  WorldSettings s;
  s.gravity_m_s2 = {};
  s.time_step_fraction = 0.5;
  World w(s);
  const MaterialId id = w.add_material({"soil", 1e8, 0.3, 2650.0});
  w.set_pair_properties(id, id, PairProperties{});
  const TemplateId odd = w.add_clump_template(
      {"odd", {{{0, 0, 0}, 1e-3}, {{1.3e-3, 0, 0}, 0.8e-3}, {{0, 1.1e-3, 0.3e-3}, 0.6e-3}}});
  const ClumpId c = w.add_clump({.shape = odd, .material = id, .angular_velocity_rad_s = {10.0, 50.0, 20.0}});
  w.initialize();
  const double e0 = w.energy().total_J();
  const Vec3 w0 = w.clump_angular_velocity_rad_s(c);
  double worst = 0.0, min_cos = 1.0;
  for (int k = 0; k < 50000; ++k) {
    ASSERT_TRUE(w.step());
    const Vec3 wk = w.clump_angular_velocity_rad_s(c);
    if (k % 10 == 0) worst = std::max(worst, std::abs(w.energy().total_J() - e0) / e0);
    min_cos = std::min(min_cos, dot(wk, w0) / (norm(wk) * norm(w0)));
  }
  std::printf("asymmetric tumble: energy drift %.2e, spin axis moved up to %.1f deg\n", worst,
              std::acos(min_cos) * 180 / pi);
  EXPECT_LT(worst, 1e-5);
  EXPECT_LT(min_cos, std::cos(10 * pi / 180));  // really tumbling, not a trivial spin
}

// A flat three-sphere clump cannot roll: it starts sliding at tan(theta) = mu_s.
double clump_incline_displacement(double theta, double duration_s) {
  const double r = 2e-3, g = 9.81;
  WorldSettings s;
  s.gravity_m_s2 = {g * std::sin(theta), 0, -g * std::cos(theta)};
  s.models.rolling = RollingModel::none;
  World w(s);
  const MaterialId id = w.add_material({"stiff", 1e9, 0.3, 2650.0});
  PairProperties p;
  p.restitution = 0.3;
  p.sliding_friction = 0.5;
  w.set_pair_properties(id, id, p);
  w.add_wall("floor", PlaneWall{{0, 0, 0}, {0, 0, 1}}, id);
  std::vector<SphereElement> tri;
  for (int k = 0; k < 3; ++k)
    tri.push_back({{1.5 * r * std::cos(2 * pi * k / 3), 1.5 * r * std::sin(2 * pi * k / 3), 0}, r});
  const TemplateId t = w.add_clump_template({"triangle", tri});
  const ClumpId c = w.add_clump({.shape = t, .position_m = {0, 0, r}, .material = id});
  w.initialize();
  EXPECT_TRUE(w.advance(0.05));  // settle onto the floor
  const double x0 = w.clump_position_m(c).x;
  EXPECT_TRUE(w.advance(duration_s));
  return w.clump_position_m(c).x - x0;
}

TEST(ClumpFriction, SlidingStartsAtTanThetaEqualsMuSWithinHalfDegree) {
  const double onset = std::atan(0.5), half_deg = 0.5 * pi / 180;
  const double below = clump_incline_displacement(onset - half_deg, 0.2);
  const double above = clump_incline_displacement(onset + half_deg, 0.2);
  std::printf("clump incline: %.3e m at onset - 0.5 deg, %.3e m at onset + 0.5 deg\n", below, above);
  EXPECT_LT(std::abs(below), 1e-5);
  EXPECT_GT(above, 1e-3);
  // well above the onset: a = g (sin - mu cos), sliding from the start (incl. the 0.05 s settle)
  const double theta = onset + 5 * pi / 180;
  const double a = 9.81 * (std::sin(theta) - 0.5 * std::cos(theta));
  const double expected = 0.5 * a * (0.25 * 0.25 - 0.05 * 0.05);
  const double x = clump_incline_displacement(theta, 0.2);
  std::printf("clump incline +5 deg: %.4e m vs %.4e m (ratio %.4f)\n", x, expected, x / expected);
  EXPECT_NEAR(x / expected, 1.0, 0.02);
}

TEST(ClumpWalls, ClumpRestsOnFloorWithItsUnionWeight) {
  WorldSettings s;
  World w(s);
  const MaterialId id = w.add_material({"soil", 1e8, 0.3, 2650.0});
  PairProperties p;
  p.restitution = 0.2;
  p.rolling_friction = 0.1;
  w.set_pair_properties(id, id, p);
  const WallId floor = w.add_wall("floor", PlaneWall{{0, 0, 0}, {0, 0, 1}}, id);
  const TemplateId e = w.add_clump_template(ellipsoid_template(2e-3, 1.5e-3, 1e-3, 30));
  const ClumpId c = w.add_clump({.shape = e, .position_m = {0, 0, 4e-3}, .orientation = axis_angle({1, 0, 0}, 0.3),
                                 .material = id});
  w.initialize();
  ASSERT_TRUE(w.advance(0.5)) << w.error()->message;
  EXPECT_NEAR(-w.wall_force_N(floor).z / (w.clump_mass_kg(c) * 9.81), 1.0, 0.01);
  EXPECT_LT(norm(w.clump_velocity_m_s(c)), 1e-4);
}

}  // namespace
}  // namespace soilcal::core
