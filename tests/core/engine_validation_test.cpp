// Validation of the engine against analytic results; each test asserts a number.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <random>

#include "core/contact/jkr_normal.hpp"
#include "core/time_step.hpp"
#include "core/world.hpp"

namespace soilcal::core {
namespace {

constexpr double pi = std::numbers::pi;

double sphere_mass(double r, double rho) { return rho * 4.0 / 3.0 * pi * r * r * r; }

// ---- Hertz head-on collision -------------------------------------------------------------
struct Collision {
  double contact_time_s = 0.0;
  double restitution = 0.0;
};

Collision head_on(double e, double v_approach) {
  const Material m{"glass", 7e10, 0.25, 2500.0};
  const double r = 1e-3;
  const double mass = sphere_mass(r, m.density_kg_m3);
  const double e_star = effective_youngs_modulus_Pa(m, m);
  const double tc = hertz_contact_time_s(mass / 2, r / 2, e_star, v_approach);
  WorldSettings s;
  s.gravity_m_s2 = {};
  s.models.rolling = RollingModel::none;
  s.time_step_s = tc / 2000.0;
  World w(s);
  const MaterialId id = w.add_material(m);
  PairProperties p;
  p.restitution = e;
  p.sliding_friction = 0.5;
  w.set_pair_properties(id, id, p);
  const double gap = 1e-6;
  const ParticleId a = w.add_sphere({{-r - gap, 0, 0}, r, id, {0.5 * v_approach, 0, 0}});
  const ParticleId b = w.add_sphere({{r + gap, 0, 0}, r, id, {-0.5 * v_approach, 0, 0}});
  w.initialize();
  Collision c;
  std::uint64_t in_contact = 0;
  bool touched = false;
  for (int k = 0; k < 100000; ++k) {
    EXPECT_TRUE(w.step());
    if (w.contact_count() > 0) {
      ++in_contact;
      touched = true;
    } else if (touched) {
      break;
    }
  }
  c.contact_time_s = static_cast<double>(in_contact) * w.time_step_s();
  c.restitution = (w.velocity_m_s(b).x - w.velocity_m_s(a).x) / v_approach;
  return c;
}

TEST(HertzCollision, ContactTimeMatchesClosedForm) {
  for (double v : {0.1, 1.0, 5.0}) {
    const Collision c = head_on(1.0, v);
    const Material m{"glass", 7e10, 0.25, 2500.0};
    const double tc = hertz_contact_time_s(sphere_mass(1e-3, 2500.0) / 2, 0.5e-3,
                                           effective_youngs_modulus_Pa(m, m), v);
    // issue 3 quotes 2.87 (m*^2/(R* E*^2 v))^(1/5); the exact constant is 2.868
    std::printf("Hertz v = %.2f m/s: contact time %.6e s, closed form %.6e s, ratio %.5f, e = %.5f\n", v,
                c.contact_time_s, tc, c.contact_time_s / tc, c.restitution);
    EXPECT_NEAR(c.contact_time_s / tc, 1.0, 0.01) << "v = " << v;
    EXPECT_NEAR(c.restitution, 1.0, 0.01);
  }
}

TEST(HertzCollision, RestitutionMatchesInputOver0p1To0p9) {
  for (double e : {0.1, 0.2, 0.3, 0.5, 0.7, 0.9}) {
    const Collision c = head_on(e, 1.0);
    std::printf("restitution: input %.2f, measured %.6f\n", e, c.restitution);
    EXPECT_NEAR(c.restitution / e, 1.0, 0.01) << "e = " << e;
  }
  // velocity independent, as the nonlinear damping of Eq. 4 makes it
  EXPECT_NEAR(head_on(0.5, 0.05).restitution / 0.5, 1.0, 0.01);
}

// ---- JKR through the engine: pairs across a gap, pull-off -----------------------------------
TEST(JkrEngine, PullOffForceAndCriticalSeparation) {
  const Material soil{"soil", 8.4e7, 0.4, 2650.0};  // Liu et al. 2023, Table 6
  const double gamma = 0.33, r = 1e-3, r_star = 0.5e-3;
  const double e_star = effective_youngs_modulus_Pa(soil, soil);
  const double d0 = jkr_zero_load_overlap_m(gamma, r_star, e_star);
  const double dc = jkr_critical_overlap_m(gamma, r_star, e_star);
  WorldSettings s;
  s.gravity_m_s2 = {};
  s.models.normal = NormalModel::jkr;
  s.models.rolling = RollingModel::none;
  World w(s);
  const MaterialId id = w.add_material(soil);
  PairProperties p;
  p.surface_energy_J_m2 = gamma;
  w.set_pair_properties(id, id, p);
  // both fixed: B is pulled away at constant speed (displacement control) from overlap 2 d0
  const double v = 2e-4;
  w.add_sphere({{0, 0, 0}, r, id, {}, {}, true});
  const ParticleId b = w.add_sphere({{2 * r - 2 * d0, 0, 0}, r, id, {v, 0, 0}, {}, true});
  w.initialize();
  double max_attraction = 0.0, last_gap_force = 0.0;
  bool attraction_across_gap = false;
  for (int k = 0; k < 200000; ++k) {
    ASSERT_TRUE(w.step());
    const double overlap = 2 * r - w.position_m(b).x;
    const double f = -w.force_N(b).x;  // > 0: B pulled back towards A
    max_attraction = std::max(max_attraction, f);
    if (overlap < 0.0 && overlap > dc && f > 0.0) attraction_across_gap = true;
    if (overlap < dc * 1.001) {  // just past the critical separation: no force
      last_gap_force = f;
      break;
    }
    if (overlap > dc * 0.999) last_gap_force = f;
  }
  const double pull_off = jkr_pull_off_force_N(gamma, r_star);
  std::printf("JKR engine: max attraction %.6e N, 3 pi gamma R* = %.6e N, ratio %.5f\n",
              max_attraction, pull_off, max_attraction / pull_off);
  EXPECT_NEAR(max_attraction / pull_off, 1.0, 0.01);
  EXPECT_TRUE(attraction_across_gap);
  EXPECT_EQ(last_gap_force, 0.0);
}

// ---- friction: rolling and sliding on a plane -------------------------------------------------
struct PlaneRun {
  double distance_m = 0.0;
  double final_speed_m_s = 0.0;
  double final_spin_rad_s = 0.0;
};

PlaneRun roll_on_plane(double v0, double spin0, double mu_s, double mu_r, RollingModel model,
                       double duration_s, double rolling_damping_ratio = 0.0) {
  const Material m{"stiff", 1e9, 0.3, 2650.0};
  const double r = 5e-3, g = 9.81;
  WorldSettings s;
  s.gravity_m_s2 = {0, 0, -g};
  s.models.rolling = model;
  World w(s);
  const MaterialId id = w.add_material(m);
  PairProperties p;
  p.restitution = 0.3;
  p.sliding_friction = mu_s;
  p.rolling_friction = mu_r;
  p.rolling_damping_ratio = rolling_damping_ratio;
  w.set_pair_properties(id, id, p);
  w.add_wall("floor", PlaneWall{{0, 0, 0}, {0, 0, 1}}, id);
  // start at the static Hertz overlap so there is no bounce
  const double e_star = effective_youngs_modulus_Pa(m, m);
  const double weight = sphere_mass(r, m.density_kg_m3) * g;
  const double overlap = std::pow(weight / (4.0 / 3.0 * e_star * std::sqrt(r)), 2.0 / 3.0);
  const ParticleId b = w.add_sphere({{0, 0, r - overlap}, r, id, {v0, 0, 0}, {0, spin0, 0}});
  w.initialize();
  EXPECT_TRUE(w.advance(duration_s)) << (w.error() ? w.error()->message : "");
  return {w.position_m(b).x, norm(w.velocity_m_s(b)), norm(w.angular_velocity_rad_s(b))};
}

TEST(Friction, RollingSphereStopsAfter7V2Over10MuRG) {
  const double v0 = 0.1, r = 5e-3, mu_r = 0.1, g = 9.81;
  const PlaneRun run = roll_on_plane(v0, v0 / r, 0.5, mu_r, RollingModel::constant_torque, 0.3);
  const double expected = 7 * v0 * v0 / (10 * mu_r * g);
  std::printf("rolling stop: %.6e m, theory %.6e m, ratio %.5f; final v %.2e, spin %.2e\n", run.distance_m,
              expected, run.distance_m / expected, run.final_speed_m_s, run.final_spin_rad_s);
  EXPECT_NEAR(run.distance_m / expected, 1.0, 0.01);
  // the at-rest fix: it stops for good (no oscillating spin)
  EXPECT_LT(run.final_speed_m_s, 1e-6);
  EXPECT_LT(run.final_spin_rad_s, 1e-3);
}

TEST(Friction, SlidingThenRollingStopsAfter0p0484m) {
  // issue 3: mu_s = 0.5, mu_r = 0.2, v0 = 0.5 m/s, no spin; theory 0.04842 m
  const double v0 = 0.5, mu_s = 0.5, mu_r = 0.2, g = 9.81;
  const double t1 = v0 / (g * (mu_s + 2.5 * (mu_s - mu_r)));  // end of slip
  const double v1 = v0 - mu_s * g * t1;
  const double expected = v0 * t1 - 0.5 * mu_s * g * t1 * t1 + 7 * v1 * v1 / (10 * mu_r * g);
  EXPECT_NEAR(expected, 0.0484, 0.0001);
  const PlaneRun run = roll_on_plane(v0, 0.0, mu_s, mu_r, RollingModel::constant_torque, 0.4);
  std::printf("slide then roll: %.6e m, theory %.6e m, ratio %.5f\n", run.distance_m, expected,
              run.distance_m / expected);
  EXPECT_NEAR(run.distance_m / expected, 1.0, 0.01);
  EXPECT_LT(run.final_speed_m_s, 1e-6);
}

TEST(Friction, EpsdRollingLeavesNoResidualSpin) {
  // with Ai et al.'s recommended rolling damping eta_r = 0.3 the spring's oscillation dies out
  const PlaneRun run = roll_on_plane(0.05, 10.0, 0.5, 0.2, RollingModel::epsd, 0.5, 0.3);
  std::printf("EPSD (eta_r 0.3) at rest: spin %.3e rad/s, speed %.3e m/s\n", run.final_spin_rad_s,
              run.final_speed_m_s);
  EXPECT_LT(run.final_spin_rad_s, 1e-6);
  EXPECT_LT(run.final_speed_m_s, 1e-8);
  // without it (LIGGGHTS epsd2) only the contact dampers act: record, do not assert
  const PlaneRun plain = roll_on_plane(0.05, 10.0, 0.5, 0.2, RollingModel::epsd, 0.5, 0.0);
  std::printf("EPSD (eta_r 0) after 0.5 s: spin %.3e rad/s\n", plain.final_spin_rad_s);
}

// Sliding onset at tan(theta) = mu_s. The body must not roll: a sphere whose EPSD rolling
// resistance mu_r = 1 exceeds tan(theta) holds any torque up to mu_r R F_n, so it behaves as a
// non-rolling block. The incline is a tilted gravity vector on a horizontal plane.
double incline_displacement(double theta_rad, double duration_s) {
  const Material m{"stiff", 1e9, 0.3, 2650.0};
  const double r = 5e-3, g = 9.81;
  WorldSettings s;
  s.gravity_m_s2 = {g * std::sin(theta_rad), 0, -g * std::cos(theta_rad)};
  s.models.rolling = RollingModel::epsd;
  World w(s);
  const MaterialId id = w.add_material(m);
  PairProperties p;
  p.restitution = 0.3;
  p.sliding_friction = 0.5;
  p.rolling_friction = 1.0;
  p.rolling_damping_ratio = 0.3;
  w.set_pair_properties(id, id, p);
  w.add_wall("floor", PlaneWall{{0, 0, 0}, {0, 0, 1}}, id);
  const double weight = sphere_mass(r, m.density_kg_m3) * g * std::cos(theta_rad);
  const double overlap = std::pow(weight / (4.0 / 3.0 * effective_youngs_modulus_Pa(m, m) * std::sqrt(r)), 2.0 / 3.0);
  const ParticleId b = w.add_sphere({{0, 0, r - overlap}, r, id});
  w.initialize();
  EXPECT_TRUE(w.advance(duration_s));
  return w.position_m(b).x;
}

TEST(Friction, SlidingStartsAtTanThetaEqualsMuS) {
  const double onset = std::atan(0.5);
  const double half_deg = 0.5 * pi / 180.0;
  const double t = 0.2;
  // 0.5 deg below: sticks (only the springs' elastic give, a few micrometres at most)
  const double below = incline_displacement(onset - half_deg, t);
  // 0.5 deg above: slides (a = g (sin - mu cos) ~ 0.096 m/s^2, ~1.9 mm in 0.2 s)
  const double above = incline_displacement(onset + half_deg, t);
  std::printf("incline: %.3e m at onset - 0.5 deg, %.3e m at onset + 0.5 deg\n", below, above);
  EXPECT_LT(std::abs(below), 1e-5);
  EXPECT_GT(above, 1e-3);
  // well above the onset the sliding acceleration is g (sin - mu cos)
  const double theta = onset + 5.0 * pi / 180.0;
  const double a = 9.81 * (std::sin(theta) - 0.5 * std::cos(theta));
  EXPECT_NEAR(incline_displacement(theta, t) / (0.5 * a * t * t), 1.0, 0.02);
}

// ---- energy -----------------------------------------------------------------------------------
struct Box {
  World world;
  explicit Box(WorldSettings s) : world(std::move(s)) {}
};

void fill_box(World& w, double e, double mu_s, int n_side, std::uint64_t seed) {
  const Material m{"soil", 1e8, 0.3, 2650.0};
  const MaterialId id = w.add_material(m);
  PairProperties p;
  p.restitution = e;
  p.sliding_friction = mu_s;
  p.rolling_friction = mu_s > 0 ? 0.1 : 0.0;
  w.set_pair_properties(id, id, p);
  const double r = 1e-3, spacing = 2.6e-3, half = 0.5 * n_side * spacing + 1e-3;
  w.add_open_box("box", {-half, -half, 0}, {half, half, 4 * half}, id);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.2e-3, 0.2e-3), speed(-0.3, 0.3);
  for (int i = 0; i < n_side; ++i)
    for (int j = 0; j < n_side; ++j)
      for (int k = 0; k < n_side; ++k)
        w.add_sphere({{-half + 1.3e-3 + i * spacing + jitter(rng), -half + 1.3e-3 + j * spacing + jitter(rng),
                       1.5e-3 + k * spacing + jitter(rng)},
                      r, id, {speed(rng), speed(rng), speed(rng)}});
}

TEST(Energy, ConservedWithinHalfPercentOver1e5StepsWithoutDissipation) {
  WorldSettings s;
  s.models.rolling = RollingModel::none;
  World w(s);
  fill_box(w, 1.0, 0.0, 3, 7);
  w.initialize();
  const double e0 = w.energy().total_J();
  double worst = 0.0;
  for (int k = 0; k < 100000; ++k) {
    ASSERT_TRUE(w.step());
    if (k % 50 == 0) worst = std::max(worst, std::abs(w.energy().total_J() - e0));
  }
  worst = std::max(worst, std::abs(w.energy().total_J() - e0));
  std::printf("energy e=1: worst drift %.3e of %.6e J over 1e5 steps, %llu rebuilds\n", worst / e0, e0,
              static_cast<unsigned long long>(w.neighbor_rebuilds()));
  EXPECT_LT(worst / e0, 0.005);
  EXPECT_GT(w.neighbor_rebuilds(), 1u);
}

TEST(Energy, DampingAndFrictionNeverIncreaseEnergy) {
  World w{WorldSettings{}};
  fill_box(w, 0.5, 0.5, 3, 11);
  w.initialize();
  const double e0 = w.energy().total_J();
  double previous = e0, worst_rise = 0.0;
  for (int k = 0; k < 20000; ++k) {
    ASSERT_TRUE(w.step());
    const double e = w.energy().total_J();
    worst_rise = std::max(worst_rise, e - previous);
    previous = e;
  }
  // per-step rises are at most the integrator's O(dt^2) noise, far below the losses
  std::printf("damped: worst per-step rise %.3e of E0, final E/E0 %.4f\n", worst_rise / e0, previous / e0);
  EXPECT_LT(worst_rise / e0, 1e-4);
  EXPECT_LT(previous, 0.9 * e0);
}

// ---- history and determinism ----------------------------------------------------------------
TEST(History, SurvivesNeighbourRebuildsAndResorting) {
  // a sphere stuck on a 20 deg "incline" (mu_s = 0.5): its tangential spring carries the load;
  // rebuilding (and re-sorting) every step must not lose it, or the sphere would creep down
  auto run = [](bool rebuild_every_step, bool reverse_insertion) {
    const Material m{"stiff", 1e9, 0.3, 2650.0};
    const double theta = 20.0 * pi / 180.0, g = 9.81, r = 2e-3;
    WorldSettings s;
    s.gravity_m_s2 = {g * std::sin(theta), 0, -g * std::cos(theta)};
    s.models.rolling = RollingModel::epsd;
    World w(s);
    const MaterialId id = w.add_material(m);
    PairProperties p;
    p.restitution = 0.3;
    p.sliding_friction = 0.5;
    p.rolling_friction = 0.8;
    p.rolling_damping_ratio = 0.3;
    w.set_pair_properties(id, id, p);
    w.add_wall("floor", PlaneWall{{0, 0, 0}, {0, 0, 1}}, id);
    // a short row of touching spheres resting on the floor, and one on top of two of them
    std::vector<Vec3> at = {{0, 0, r}, {2 * r, 0, r}, {4 * r, 0, r}, {r, 0, r + std::sqrt(3.0) * r}};
    if (reverse_insertion) std::reverse(at.begin(), at.end());
    for (const Vec3& x : at) w.add_sphere({x, r, id});
    w.initialize();
    for (int k = 0; k < 3000; ++k) {
      if (rebuild_every_step) w.request_rebuild();
      EXPECT_TRUE(w.step());
    }
    std::vector<Vec3> out;
    for (ParticleId i = 0; i < 4; ++i) out.push_back(w.position_m(reverse_insertion ? 3 - i : i));
    return out;
  };
  const auto plain = run(false, false);
  const auto rebuilt = run(true, false);
  const auto reversed = run(true, true);  // other pair orientation: exercises the sign rule
  for (int i = 0; i < 4; ++i) {
    EXPECT_LT(norm(plain[i] - rebuilt[i]), 1e-12) << i;
    EXPECT_LT(norm(plain[i] - reversed[i]), 1e-12) << i;
  }
}

std::vector<Vec3> box_run(int threads, int steps) {
  WorldSettings s;
  s.threads = threads;
  World w(s);
  fill_box(w, 0.3, 0.5, 6, 42);
  w.initialize();
  for (int k = 0; k < steps; ++k) EXPECT_TRUE(w.step());
  std::vector<Vec3> x;
  for (ParticleId i = 0; i < w.particle_count(); ++i) x.push_back(w.position_m(i));
  return x;
}

TEST(Determinism, SameInputGivesBitwiseIdenticalResult) {
  const auto a = box_run(1, 3000), b = box_run(1, 3000);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)), 0);
}

TEST(Determinism, TwoThreadsBitwiseReproducibleAndCloseToOne) {
  const auto a = box_run(2, 1000), b = box_run(2, 1000);
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)), 0);
  // another thread count sums in another order: same physics up to rounding (short run,
  // before the rounding differences of a granular flow grow)
  const auto one = box_run(1, 300), two = box_run(2, 300);
  double worst = 0.0;
  for (std::size_t i = 0; i < one.size(); ++i) worst = std::max(worst, norm(one[i] - two[i]));
  EXPECT_LT(worst, 1e-12);
}

// ---- walls, safety ------------------------------------------------------------------------------
TEST(Walls, FloorCarriesTheWeightAndCylinderTheSideLoad) {
  World w{WorldSettings{}};
  fill_box(w, 0.2, 0.5, 3, 3);
  w.initialize();
  ASSERT_TRUE(w.advance(0.6));
  double weight = 0.0;
  for (ParticleId i = 0; i < w.particle_count(); ++i) weight += w.mass_kg(i) * 9.81;
  double vertical = 0.0;
  for (WallId k = 0; k < 5; ++k) vertical += w.wall_force_N(k).z;
  std::printf("walls: floor+sides vertical %.6e N vs weight %.6e N\n", -vertical, weight);
  EXPECT_NEAR(-vertical / weight, 1.0, 0.01);

  // one sphere in a vertical tube, gravity sideways: the tube takes m g
  const Material m{"stiff", 1e9, 0.3, 2650.0};
  WorldSettings s;
  s.gravity_m_s2 = {9.81, 0, 0};
  World t(s);
  const MaterialId id = t.add_material(m);
  t.set_pair_properties(id, id, PairProperties{});
  const WallId tube = t.add_wall("tube", CylinderWall{{0, 0, 0}, {0, 0, 1}, 0.01, 0.05}, id);
  const ParticleId b = t.add_sphere({{0.008, 0, 0}, 2e-3, id});
  t.initialize();
  ASSERT_TRUE(t.advance(0.3));
  EXPECT_NEAR(t.wall_force_N(tube).x / (t.mass_kg(b) * 9.81), 1.0, 0.01);
}

TEST(Safety, StepAboveRayleighLimitIsRefusedWithBothNumbers) {
  WorldSettings s;
  s.time_step_s = 1.0;
  World w(s);
  const MaterialId id = w.add_material({"soil", 1e8, 0.3, 2650.0});
  w.set_pair_properties(id, id, PairProperties{});
  w.add_sphere({{0, 0, 0}, 1e-3, id});
  try {
    w.initialize();
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("time_step_s = 1 s"), std::string::npos) << msg;
    EXPECT_NE(msg.find("Rayleigh"), std::string::npos) << msg;
  }
}

TEST(Safety, DivergenceStopsWithParticleAndTime) {
  WorldSettings s;
  s.max_speed_m_s = 10.0;
  World w(s);
  const MaterialId id = w.add_material({"soil", 1e8, 0.3, 2650.0});
  w.set_pair_properties(id, id, PairProperties{});
  w.add_sphere({{0, 0, 0}, 1e-3, id});
  w.add_sphere({{1, 0, 0}, 1e-3, id, {0, 0, -9.99}});  // gravity takes it past 10 m/s
  w.initialize();
  EXPECT_FALSE(w.advance(1.0));
  ASSERT_TRUE(w.error().has_value());
  EXPECT_EQ(w.error()->particle, 1u);
  EXPECT_EQ(w.error()->kind, SimulationError::Kind::speed);
  EXPECT_GT(w.error()->time_s, 0.0);
  EXPECT_NE(w.error()->message.find("particle 1"), std::string::npos);
  EXPECT_FALSE(w.step());  // stays stopped
}

}  // namespace
}  // namespace soilcal::core
