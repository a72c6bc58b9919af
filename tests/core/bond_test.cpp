// Hertz-Mindlin with Bonding (core/contact/bond.hpp): each test measures a bond against its
// closed form (stiffness, moment rates, breakage stresses, oscillation periods, energy).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "core/world.hpp"

namespace soilcal::core {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double inf = std::numeric_limits<double>::infinity();

// Liu et al. 2023, Table 6: S_n = S_t = 1e5 N/m^3, sigma_max = tau_max = 8e3 Pa, R_b = 5 mm
BondProperties table6() { return {1e5, 1e5, 8e3, 8e3, 5e-3}; }

// closed forms written out here (not taken from BondLaw), so a wrong constant in the law fails
double area(double rb) { return pi * rb * rb; }
double polar(double rb) { return 0.5 * pi * rb * rb * rb * rb; }
double sphere_mass(double r) { return 2650.0 * 4.0 / 3.0 * pi * r * r * r; }

WorldSettings settings(double dt_s, Vec3 gravity = {}) {
  WorldSettings s;
  s.gravity_m_s2 = gravity;
  s.models.normal = NormalModel::hertz;
  s.models.rolling = RollingModel::none;
  s.time_step_s = dt_s;
  return s;
}

MaterialId add_soil(World& w) {
  const MaterialId soil = w.add_material({"soil", 8.4e7, 0.4, 2650.0});  // G = 3e7 Pa (Table 6)
  w.set_pair_properties(soil, soil, {.restitution = 0.5, .sliding_friction = 0.5});
  return soil;
}

// Two kinematic (fixed) spheres of radius r on the x axis with a gap; b moves and spins as told.
struct Pair {
  World w;
  ParticleId a = 0, b = 0;
};

void make_pair(Pair& p, double r, double gap, Vec3 v_b, Vec3 w_a, Vec3 w_b, const BondProperties& bond) {
  const MaterialId soil = add_soil(p.w);
  p.a = p.w.add_sphere({.position_m = {0, 0, 0}, .radius_m = r, .material = soil,
                        .angular_velocity_rad_s = w_a, .fixed = true});
  p.b = p.w.add_sphere({.position_m = {2 * r + gap, 0, 0}, .radius_m = r, .material = soil,
                        .velocity_m_s = v_b, .angular_velocity_rad_s = w_b, .fixed = true});
  p.w.initialize();
  ASSERT_EQ(p.w.form_bonds(bond, {.include_fixed_pairs = true}), 1u);
}

// ---- pull to break ---------------------------------------------------------------------
TEST(Bond, PulledPairBreaksAtCriticalNormalStressTimesArea) {
  const BondProperties bond = table6();
  const double r = 5e-3, speed = 0.01;  // 1 cm/s
  Pair p{World(settings(1e-4)), 0, 0};
  make_pair(p, r, 1e-4, {speed, 0, 0}, {}, {}, bond);
  const double x0 = p.w.position_m(p.b).x;
  double max_force = 0.0, stretch_at_break = 0.0;
  for (int k = 0; k < 200000 && p.w.intact_bond_count() == 1; ++k) {
    ASSERT_TRUE(p.w.step());
    if (p.w.intact_bond_count() == 1) {
      // tension pulls the spheres together: a (at -x) is pulled towards +x
      EXPECT_GE(p.w.force_N(p.a).x, 0.0);
      max_force = std::max(max_force, p.w.force_N(p.a).x);
    } else {
      stretch_at_break = p.w.position_m(p.b).x - x0;
    }
  }
  const double f_expected = bond.critical_normal_stress_Pa * area(bond.disk_radius_m);
  const double stretch_expected = f_expected / (bond.normal_stiffness_N_m3 * area(bond.disk_radius_m));
  std::printf("pull: peak bond force %.6f N (sigma_max A_b = %.6f N), stretch at break %.5f m "
              "(sigma_max / S_n = %.5f m), %llu rebuilds\n",
              max_force, f_expected, stretch_at_break, stretch_expected,
              static_cast<unsigned long long>(p.w.neighbor_rebuilds()));
  ASSERT_EQ(p.w.broken_bond_count(), 1u);
  EXPECT_EQ(p.w.bond_breakage().normal, 1u);
  EXPECT_NEAR(max_force / f_expected, 1.0, 0.01);
  EXPECT_NEAR(stretch_at_break / stretch_expected, 1.0, 0.01);
  // broken: nothing holds them any more
  ASSERT_TRUE(p.w.step());
  EXPECT_EQ(p.w.force_N(p.a), Vec3{});
  EXPECT_TRUE(p.w.bonds().empty());
}

// ---- stiffnesses -----------------------------------------------------------------------
TEST(Bond, AxialAndShearStiffnessAreSnAbAndStAb) {
  const BondProperties bond{1e5, 4e4, inf, inf, 5e-3};  // S_t != S_n: each must be the right one
  const double r = 5e-3, speed = 1e-3, dt = 1e-4;
  const int steps = 1000;  // 0.1 mm
  for (int shear = 0; shear < 2; ++shear) {
    Pair p{World(settings(dt)), 0, 0};
    const Vec3 v = shear ? Vec3{0, speed, 0} : Vec3{speed, 0, 0};
    make_pair(p, r, 1e-4, v, {}, {}, bond);
    const Vec3 x0 = p.w.position_m(p.b);
    for (int k = 0; k < steps; ++k) ASSERT_TRUE(p.w.step());
    const Vec3 u = p.w.position_m(p.b) - x0;
    const Vec3 f_b = -p.w.force_N(p.a);  // force of the bond on b
    const double measured = shear ? -f_b.y / u.y : -f_b.x / u.x;
    const double expected = (shear ? bond.shear_stiffness_N_m3 : bond.normal_stiffness_N_m3) * area(bond.disk_radius_m);
    std::printf("%s stiffness: %.6f N/m (expected %.6f N/m) at %.3e m\n", shear ? "shear" : "axial", measured,
                expected, shear ? u.y : u.x);
    EXPECT_NEAR(measured / expected, 1.0, 0.01);
  }
}

// Both spheres spin at W about the x axis while b slides along y at v. The glued points sit on
// each sphere's own spin axis, so the bond's shear is b's translation, k_t v t along -y on a,
// fixed in the world. The engine gets this only if two terms cancel: the stored force turned
// with the mean spin about n (contact/bond.hpp) and the bond-point velocity d (W x n) from the
// slight tilt of n; either one alone leaves a z component of order k_t v W t^2 / 2, 1.5 times
// the shear here.
TEST(Bond, ShearOfSpinningSpheresFollowsTheGluedPoints) {
  const BondProperties bond{1e5, 4e4, inf, inf, 5e-3};
  const double r = 5e-3, v = 1e-4, spin = 10.0, dt = 1e-5;
  Pair p{World(settings(dt)), 0, 0};
  make_pair(p, r, 1e-4, {0, v, 0}, {spin, 0, 0}, {spin, 0, 0}, bond);
  const auto steps = static_cast<int>(std::lround(pi / spin / dt));
  for (int k = 0; k < steps; ++k) ASSERT_TRUE(p.w.step());
  const Vec3 f = p.w.force_N(p.a);
  const double t = p.w.time_s();
  const double k_t = bond.shear_stiffness_N_m3 * area(bond.disk_radius_m);
  std::printf("spinning pair: F_t on a = (%.6e, %.6e) N, k_t v t = %.6e N, one term alone: |F_z| ~ %.1e N\n",
              f.y, f.z, k_t * v * t, 0.5 * k_t * v * spin * t * t);
  EXPECT_NEAR(f.y / (k_t * v * t), 1.0, 0.01);
  EXPECT_LT(std::abs(f.z), 1e-3 * f.y);
}

// An overlapping bonded pair feels the Hertz contact and the bond side by side (EDEM):
// pushed together by delta, F = 4/3 E* sqrt(R*) delta^1.5 + S_n A_b delta (kinematic spheres:
// m* = 0, so no contact damping).
TEST(Bond, CompressedBondActsBesideTheHertzContact) {
  const BondProperties bond{1.3e8, 1.3e8, inf, inf, 5e-3};  // k_n delta about the Hertz force here
  const double r = 5e-3, speed = 1e-3, dt = 1e-4;
  Pair p{World(settings(dt)), 0, 0};
  make_pair(p, r, 0.0, {-speed, 0, 0}, {}, {}, bond);
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(p.w.step());  // 1e-5 m
  const double delta = 2 * r - (p.w.position_m(p.b).x - p.w.position_m(p.a).x);
  const double e_star = 8.4e7 / (2.0 * (1.0 - 0.4 * 0.4));
  const double hertz = 4.0 / 3.0 * e_star * std::sqrt(0.5 * r) * std::pow(delta, 1.5);
  const double k_n = bond.normal_stiffness_N_m3 * area(bond.disk_radius_m);
  const double push = -p.w.force_N(p.a).x;  // a is pushed away from b (-x)
  std::printf("compressed bonded pair: %.6f N at delta %.3e m = Hertz %.6f N + bond %.6f N (sum %.6f N)\n", push,
              delta, hertz, k_n * delta, hertz + k_n * delta);
  EXPECT_EQ(p.w.pair_contact_count(), 1u);
  EXPECT_LT(p.w.bonds()[0].normal_force_N, 0.0);  // compression
  EXPECT_NEAR(push / (hertz + k_n * delta), 1.0, 0.01);
  EXPECT_NEAR((push - hertz) / (k_n * delta), 1.0, 0.01);
}

// ---- moment rates and breakage by twisting / bending ------------------------------------
TEST(Bond, TwistAndBendRatesAreStJAndSnHalfJAndBreakAtEqs12And13) {
  const BondProperties bond{1e5, 4e4, 8e3, 8e3, 5e-3};
  const double r = 5e-3, w = 1.0, dt = 1e-4;
  const double j = polar(bond.disk_radius_m);
  for (int bend = 0; bend < 2; ++bend) {
    // opposite spins: relative rotation 2 w, no relative motion of the bond point
    const Vec3 axis = bend ? Vec3{0, 0, 1} : Vec3{1, 0, 0};
    Pair p{World(settings(dt)), 0, 0};
    make_pair(p, r, 1e-4, {}, w * axis, -w * axis, bond);
    const int probe = 1000;
    double rate = 0.0, peak_moment = 0.0;
    for (int k = 1; k < 400000 && p.w.intact_bond_count() == 1; ++k) {
      ASSERT_TRUE(p.w.step());
      if (p.w.intact_bond_count() == 0) break;
      const BondInfo b = p.w.bonds()[0];
      peak_moment = std::max(peak_moment, norm(b.moment_Nm));
      if (k == probe) rate = -dot(b.moment_Nm, axis) / (2.0 * w * probe * dt);
    }
    const double k_expected = bend ? bond.normal_stiffness_N_m3 * 0.5 * j : bond.shear_stiffness_N_m3 * j;
    // Eq. 12: sigma = 2 M R_b / J;  Eq. 13: tau = M R_b / J
    const double m_break = bend ? bond.critical_normal_stress_Pa * j / (2.0 * bond.disk_radius_m)
                                : bond.critical_shear_stress_Pa * j / bond.disk_radius_m;
    std::printf("%s: moment rate %.6e N m/rad (expected %.6e), peak moment %.6e N m (break at %.6e)\n",
                bend ? "bending" : "twisting", rate, k_expected, peak_moment, m_break);
    EXPECT_NEAR(rate / k_expected, 1.0, 0.01);
    ASSERT_EQ(p.w.broken_bond_count(), 1u);
    EXPECT_EQ(bend ? p.w.bond_breakage().normal : p.w.bond_breakage().shear, 1u);
    EXPECT_NEAR(peak_moment / m_break, 1.0, 0.01);
  }
}

// ---- the engine applies the bond to free spheres: oscillation periods -------------------
// A free sphere on a bond to a fixed anchor: axial period 2 pi sqrt(m / (S_n A_b)), torsional
// period 2 pi sqrt(I / (S_t J)), I = 2/5 m r^2. Measured as four times the time to the first
// reversal of the velocity (spin), which starts at its maximum.
TEST(Bond, FreeSphereOscillatesWithTheBondsAxialAndTorsionalPeriods) {
  const BondProperties bond{1e5, 4e4, inf, inf, 5e-3};
  const double r = 5e-3, dt = 1e-5;
  const double m = sphere_mass(r), inertia = 0.4 * m * r * r;
  for (int twist = 0; twist < 2; ++twist) {
    World w(settings(dt));
    const MaterialId soil = add_soil(w);
    const ParticleId anchor = w.add_sphere({.position_m = {0, 0, 0}, .radius_m = r, .material = soil, .fixed = true});
    const ParticleId s = w.add_sphere({.position_m = {2 * r + 1e-4, 0, 0}, .radius_m = r, .material = soil,
                                       .velocity_m_s = twist ? Vec3{} : Vec3{0.01, 0, 0},
                                       .angular_velocity_rad_s = twist ? Vec3{1, 0, 0} : Vec3{}});
    w.initialize();
    ASSERT_EQ(w.form_bonds(bond), 1u);
    (void)anchor;
    double quarter_period = 0.0;
    for (int k = 0; k < 100000; ++k) {
      ASSERT_TRUE(w.step());
      const double rate = twist ? w.angular_velocity_rad_s(s).x : w.velocity_m_s(s).x;
      if (rate < 0.0) {
        quarter_period = w.time_s() - 0.5 * dt;
        break;
      }
    }
    const double expected = 2.0 * pi * std::sqrt(twist ? inertia / (bond.shear_stiffness_N_m3 * polar(5e-3))
                                                       : m / (bond.normal_stiffness_N_m3 * area(5e-3)));
    const double measured = 4.0 * quarter_period;
    std::printf("%s period: %.6e s (expected %.6e s)\n", twist ? "torsional" : "axial", measured, expected);
    EXPECT_NEAR(measured / expected, 1.0, 0.01);
  }
}

// ---- rebuilds, re-sorts, energy, threads ------------------------------------------------
struct ChainRun {
  std::vector<Vec3> x, v, w;
  std::size_t intact = 0, broken = 0, max_contacts = 0;
  std::uint64_t rebuilds = 0;
  double max_energy_error_J = 0.0, swing_energy_J = 0.0;
};

// A chain of 8 spheres hanging from a fixed anchor by bonds only (gaps between the spheres),
// set swinging and spinning in 3-D; a rebuild (and re-sort) is forced every few steps.
ChainRun hanging_chain(int threads, int steps, int rebuild_every) {
  WorldSettings s = settings(1e-5, {0, 0, -9.81});
  s.threads = threads;
  World w(s);
  const MaterialId soil = add_soil(w);
  const double r = 2e-3, pitch = 2 * r + 2e-4;
  constexpr int n = 8;
  w.add_sphere({.position_m = {0, 0, 0}, .radius_m = r, .material = soil, .fixed = true});
  for (int k = 1; k <= n; ++k) {
    const double f = static_cast<double>(k);
    w.add_sphere({.position_m = {0, 0, -pitch * f}, .radius_m = r, .material = soil,
                  .velocity_m_s = {0.02 * f, -0.01 * f, 0.0}, .angular_velocity_rad_s = {3.0, -2.0 * f, 1.0}});
  }
  w.initialize();
  const std::size_t formed = w.form_bonds({1e8, 5e7, 1e6, 1e6, 1e-3});
  EXPECT_EQ(formed, static_cast<std::size_t>(n));
  ChainRun out;
  const double e0 = w.energy().total_J();
  out.swing_energy_J = w.energy().translational_J + w.energy().rotational_J;
  for (int k = 0; k < steps; ++k) {
    if (k % rebuild_every == 0) w.request_rebuild();
    EXPECT_TRUE(w.step());
    out.max_contacts = std::max(out.max_contacts, w.pair_contact_count());
    if (k % 100 == 0) out.max_energy_error_J = std::max(out.max_energy_error_J, std::abs(w.energy().total_J() - e0));
  }
  for (ParticleId id = 0; id <= n; ++id) {
    out.x.push_back(w.position_m(id));
    out.v.push_back(w.velocity_m_s(id));
    out.w.push_back(w.angular_velocity_rad_s(id));
  }
  out.intact = w.intact_bond_count();
  out.broken = w.broken_bond_count();
  out.rebuilds = w.neighbor_rebuilds();
  return out;
}

TEST(Bond, ChainSurvivesRebuildsConservesEnergyAndIsBitwiseIdenticalOn1And2Threads) {
  const ChainRun one = hanging_chain(1, 8000, 20);
  std::printf("chain: %zu intact, %zu broken, %llu rebuilds, energy error %.3e J of %.3e J swing energy, "
              "max pair contacts %zu, lowest sphere at z = %.5f m\n",
              one.intact, one.broken, static_cast<unsigned long long>(one.rebuilds), one.max_energy_error_J,
              one.swing_energy_J, one.max_contacts, one.x.back().z);
  EXPECT_EQ(one.intact, 8u);
  EXPECT_EQ(one.broken, 0u);
  EXPECT_GE(one.rebuilds, 400u);
  // undamped bonds and no contacts: leapfrog keeps the total energy to O((omega dt)^2)
  EXPECT_LT(one.max_energy_error_J, 1e-3 * one.swing_energy_J);
  // still a chain: the lowest sphere hangs about 8 pitches down (bonds stretch ~1e-5 m)
  EXPECT_NEAR(norm(one.x.back()), 8 * 4.2e-3, 1e-3);
  ASSERT_EQ(one.max_contacts, 0u);  // a bond-only scene: the cross-thread claim below is exact
  // shorter: on a busy machine libgomp's spinning barriers make two threads on a tiny scene
  // cost milliseconds per step
  const ChainRun short_one = hanging_chain(1, 400, 5), short_two = hanging_chain(2, 400, 5);
  EXPECT_GE(short_two.rebuilds, 80u);
  for (std::size_t k = 0; k < short_one.x.size(); ++k) {
    EXPECT_EQ(short_one.x[k], short_two.x[k]) << "sphere " << k;
    EXPECT_EQ(short_one.v[k], short_two.v[k]) << "sphere " << k;
    EXPECT_EQ(short_one.w[k], short_two.w[k]) << "sphere " << k;
  }
}

// ---- after breakage the pair is unbonded ------------------------------------------------
// Two free spheres flying apart on a Table 6 bond: it stores F^2 / (2 k_n) at the break, so
// they leave with v_rel^2 = v0^2 - F_b^2 / (k_n m*), and from then on fly freely (Hertz, no
// adhesion: no force at a gap).
TEST(Bond, BrokenPairFliesApartWithTheEnergyTheBondDidNotKeep) {
  const BondProperties bond = table6();
  const double r = 5e-3, v0 = 12.0, dt = 1e-5;
  World w(settings(dt));
  const MaterialId soil = add_soil(w);
  const ParticleId a = w.add_sphere({.position_m = {0, 0, 0}, .radius_m = r, .material = soil,
                                     .velocity_m_s = {-0.5 * v0, 0, 0}});
  const ParticleId b = w.add_sphere({.position_m = {2 * r + 1e-4, 0, 0}, .radius_m = r, .material = soil,
                                     .velocity_m_s = {0.5 * v0, 0, 0}});
  w.initialize();
  ASSERT_EQ(w.form_bonds(bond), 1u);
  while (w.intact_bond_count() == 1 && w.steps() < 100000) ASSERT_TRUE(w.step());
  ASSERT_EQ(w.bond_breakage().normal, 1u);
  const double v_break = w.velocity_m_s(b).x - w.velocity_m_s(a).x;
  for (int k = 0; k < 2000; ++k) ASSERT_TRUE(w.step());
  const double v_after = w.velocity_m_s(b).x - w.velocity_m_s(a).x;
  const double k_n = bond.normal_stiffness_N_m3 * area(bond.disk_radius_m);
  const double f_b = bond.critical_normal_stress_Pa * area(bond.disk_radius_m);
  const double m_star = 0.5 * sphere_mass(r);
  const double expected = std::sqrt(v0 * v0 - f_b * f_b / (k_n * m_star));
  std::printf("broken pair: separation speed %.6f m/s right after the break, %.6f m/s 2000 steps later "
              "(expected %.6f m/s), gap %.4f m\n",
              v_break, v_after, expected, w.position_m(b).x - w.position_m(a).x - 2 * r);
  EXPECT_NEAR(v_after / expected, 1.0, 0.01);
  EXPECT_EQ(v_after, v_break);  // no force at all once broken
  EXPECT_EQ(w.force_N(a), Vec3{});
  EXPECT_EQ(w.contact_count(), 0u);
}

// A 3 x 3 x 3 lattice of touching spheres (54 nearest-neighbour bonds at factor 1.1; the face
// diagonals at 2.83 r are out of reach) dropped on a floor at 3 m/s.
TEST(Bond, DroppedClusterBreaksSomeBondsAndCountsThemByCause) {
  World w(settings(1e-6, {0, 0, -9.81}));
  const MaterialId soil = add_soil(w);
  const MaterialId steel = w.add_material({"steel", 2.1e11, 0.3, 7850.0});
  w.set_pair_properties(soil, steel, {.restitution = 0.5, .sliding_friction = 0.5});
  const double r = 2e-3;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        w.add_sphere({.position_m = {2 * r * i, 2 * r * j, 0.005 + r + 2 * r * k}, .radius_m = r,
                      .material = soil, .velocity_m_s = {0.3, 0, -3.0}});
  w.add_wall("floor", PlaneWall{{0, 0, 0}, {0, 0, 1}}, steel);
  w.initialize();
  ASSERT_EQ(w.form_bonds({1e8, 1e8, 3e4, 3e4, 1e-3}), 54u);
  ASSERT_EQ(w.form_bonds({1e8, 1e8, 3e4, 3e4, 1e-3}), 0u);  // already bonded
  std::size_t max_intact_seen = 0;
  for (int k = 0; k < 20000; ++k) {
    ASSERT_TRUE(w.step()) << w.error()->message;
    max_intact_seen = std::max(max_intact_seen, w.intact_bond_count());
    ASSERT_EQ(w.intact_bond_count() + w.broken_bond_count(), 54u);
  }
  const BondBreakage& br = w.bond_breakage();
  std::printf("dropped cluster: %zu of 54 bonds broken (%zu normal, %zu shear), %zu intact\n",
              w.broken_bond_count(), br.normal, br.shear, w.intact_bond_count());
  EXPECT_GT(w.broken_bond_count(), 0u);
  EXPECT_EQ(br.normal + br.shear, w.broken_bond_count());
  EXPECT_EQ(w.bonds().size(), w.intact_bond_count());
  for (const BondInfo& b : w.bonds()) {
    EXPECT_LT(b.a, b.b);
    EXPECT_LE(b.normal_stress_Pa, 3e4);
    EXPECT_LE(b.shear_stress_Pa, 3e4);
  }
}

// ---- selection and validation -----------------------------------------------------------
TEST(Bond, SelectionSkipsOtherMaterialsFixedPairsAndOneClump) {
  WorldSettings s = settings(1e-5);
  s.time_step_s.reset();  // the 1 mm steel spheres need the Rayleigh step
  World w(s);
  const MaterialId soil = add_soil(w);
  const MaterialId steel = w.add_material({"steel", 2.1e11, 0.3, 7850.0});
  w.set_pair_properties(soil, steel, {.restitution = 0.5, .sliding_friction = 0.5});
  w.set_pair_properties(steel, steel, {.restitution = 0.5, .sliding_friction = 0.5});
  const double r = 1e-3;
  const ParticleId s0 = w.add_sphere({.position_m = {0, 0, 0}, .radius_m = r, .material = soil});
  const ParticleId s1 = w.add_sphere({.position_m = {2.1 * r, 0, 0}, .radius_m = r, .material = soil});
  w.add_sphere({.position_m = {4.5 * r, 0, 0}, .radius_m = r, .material = soil});  // 2.4 r from s1: too far
  const ParticleId f0 = w.add_sphere({.position_m = {0, 5 * r, 0}, .radius_m = r, .material = steel, .fixed = true});
  w.add_sphere({.position_m = {2 * r, 5 * r, 0}, .radius_m = r, .material = steel, .fixed = true});
  const ParticleId st = w.add_sphere({.position_m = {0, 3 * r, 0}, .radius_m = r, .material = steel});
  const TemplateId two = w.add_clump_template({"pair", {{{0, 0, 0}, r}, {{1.5 * r, 0, 0}, r}}});
  const ClumpId c0 = w.add_clump({.shape = two, .position_m = {0, -6 * r, 0}, .material = soil});
  const ClumpId c1 = w.add_clump({.shape = two, .position_m = {0, -8.1 * r, 0}, .material = soil});
  EXPECT_THROW(w.form_bonds(table6()), std::invalid_argument);  // before initialize()
  w.initialize();
  // soil only: s0-s1 and the two clumps' facing spheres (2 pairs), not within one clump
  EXPECT_EQ(w.form_bonds(table6(), {.materials = {soil}}), 3u);
  for (const BondInfo& b : w.bonds()) {
    if (b.a == s0) {
      EXPECT_EQ(b.b, s1);
    }
    if (w.clump_of(b.a)) {
      EXPECT_NE(*w.clump_of(b.a), *w.clump_of(b.b));
    }
  }
  (void)c0;
  (void)c1;
  // any material: st (steel, free) is 2 r from f0 (fixed) -> bonded; f0-f1, both fixed, are
  // skipped unless asked for
  EXPECT_EQ(w.form_bonds(table6()), 1u);
  std::size_t steel_bonds = 0;
  for (const BondInfo& b : w.bonds()) steel_bonds += b.a == f0 && b.b == st ? 1 : 0;
  EXPECT_EQ(steel_bonds, 1u);
  EXPECT_EQ(w.form_bonds(table6(), {.include_fixed_pairs = true}), 1u);
  EXPECT_EQ(w.intact_bond_count(), 5u);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(Bond, InvalidPropertiesAndTooStiffBondsAreRefusedNamingTheField) {
  World w(settings(1e-5));
  const MaterialId soil = add_soil(w);
  w.add_sphere({.position_m = {0, 0, 0}, .radius_m = 1e-3, .material = soil});
  w.add_sphere({.position_m = {2e-3, 0, 0}, .radius_m = 1e-3, .material = soil});
  w.initialize();
  BondProperties bad = table6();
  bad.disk_radius_m = 0.0;
  EXPECT_NE(error_of([&] { w.form_bonds(bad); }).find("bond.disk_radius_m = 0 is outside the allowed range (0, inf)"),
            std::string::npos);
  bad = table6();
  bad.shear_stiffness_N_m3 = -1.0;
  EXPECT_NE(error_of([&] { w.form_bonds(bad); }).find("bond.shear_stiffness_N_m3"), std::string::npos);
  EXPECT_NE(error_of([&] { w.form_bonds(table6(), {.contact_radius_factor = 3.0}); })
                .find("contact_radius_factor = 3 is outside the allowed range (0, 2]"),
            std::string::npos);
  // m = 1.1e-5 kg, k_n = S_n A_b: 1/omega < 5 dt once S_n A_b > m* / (5 dt)^2 = 2.2e4 N/m
  BondProperties stiff = table6();
  stiff.normal_stiffness_N_m3 = 1e10;  // k_n = 7.9e5 N/m
  const std::string e = error_of([&] { w.form_bonds(stiff); });
  std::printf("%s\n", e.c_str());
  EXPECT_NE(e.find("bond.normal_stiffness_N_m3 = 1e+10 is too stiff for the time step"), std::string::npos);
  EXPECT_EQ(w.intact_bond_count(), 0u);
  EXPECT_EQ(w.form_bonds(table6()), 1u);
}

}  // namespace
}  // namespace soilcal::core

namespace soilcal::core {
namespace {

// The bond walk-through of core/README.md, compiled and run so it cannot rot.
TEST(Bond, ReadmeWalkThrough) {
  World world(settings(1e-5, {0, 0, -9.81}));
  const MaterialId soil = add_soil(world);
  for (int k = 0; k < 4; ++k)
    world.add_sphere({.position_m = {0.0102 * k, 0, 0.1}, .radius_m = 5e-3, .material = soil});
  world.initialize();
  const BondProperties table6{.normal_stiffness_N_m3 = 1e5, .shear_stiffness_N_m3 = 1e5,
                              .critical_normal_stress_Pa = 8e3, .critical_shear_stress_Pa = 8e3,
                              .disk_radius_m = 5e-3};
  const std::size_t formed = world.form_bonds(table6, {.contact_radius_factor = 1.1, .materials = {soil}});
  EXPECT_EQ(formed, 3u);
  ASSERT_TRUE(world.advance(0.01));  // a free fall: the bonds stay unstressed
  EXPECT_EQ(world.intact_bond_count(), 3u);
  EXPECT_EQ(world.broken_bond_count(), 0u);
  EXPECT_EQ(world.bond_breakage().normal + world.bond_breakage().shear, 0u);
  for (const BondInfo& b : world.bonds()) {
    EXPECT_LT(b.a, b.b);
    EXPECT_LT(norm(b.force_N), 1e-9);
  }
}

}  // namespace
}  // namespace soilcal::core
