// EDEM's type A rolling (constant directional torque, rolling_constant_torque.hpp) against
// LIGGGHTS `rolling_friction cdt` and against the analytic sphere on an incline (issue 14, part 4):
// the stored reference (data/liggghts_rolling.txt, from data/make_liggghts_rolling_reference.sh)
// always, and a live LIGGGHTS run where installed. For a sphere on a wall the two torques are
// the same: mu_r |F_n| R with the sphere's own spin (cdt's R* = R and relative spin at a wall).
//
// A sphere of radius R on an incline tan(theta) with rolling friction mu_r rolls without slip when
// tan(theta) > mu_r, with acceleration a = 5/7 g (sin(theta) - mu_r cos(theta)) (moment balance
// about the contact point, I = 2/5 m R^2); below it, it stays at rest. Rolling to a stop on the
// flat from v0 takes 7 v0^2 / (10 mu_r g).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/world.hpp"

namespace soilcal::core {
namespace {

constexpr double kRadius_m = 5e-3, kG_m_s2 = 9.81;

double sphere_mass(double r, double rho) { return rho * 4.0 / 3.0 * M_PI * r * r * r; }

struct RollCase {
  std::string name;
  double mu_r = 0, tan_theta = 0, v0_m_s = 0, spin0_rad_s = 0, duration_s = 0;
  double x_m = 0, v_m_s = 0, spin_rad_s = 0;  // at the end
};

std::vector<RollCase> read_cases(const std::string& path) {
  std::ifstream in(path);
  std::vector<RollCase> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    RollCase c;
    if (s >> c.name >> c.mu_r >> c.tan_theta >> c.v0_m_s >> c.spin0_rad_s >> c.duration_s >> c.x_m >> c.v_m_s >>
        c.spin_rad_s)
      rows.push_back(c);
  }
  return rows;
}

// The script's setup in soilcal: same material, wall, start at the static Hertz overlap, dt 1e-6 s.
RollCase soilcal_run(const RollCase& ref) {
  const Material m{"stiff", 1e9, 0.3, 2650.0};
  const double theta = std::atan(ref.tan_theta);
  WorldSettings s;
  s.gravity_m_s2 = {kG_m_s2 * std::sin(theta), 0, -kG_m_s2 * std::cos(theta)};
  s.models.rolling = RollingModel::constant_torque;
  s.time_step_s = 1e-6;
  World w(s);
  const MaterialId id = w.add_material(m);
  PairProperties p;
  p.restitution = 0.3;
  p.sliding_friction = 0.5;
  p.rolling_friction = ref.mu_r;
  w.set_pair_properties(id, id, p);
  w.add_wall("floor", PlaneWall{{0, 0, 0}, {0, 0, 1}}, id);
  const double e_star = effective_youngs_modulus_Pa(m, m);
  const double weight = sphere_mass(kRadius_m, m.density_kg_m3) * kG_m_s2;
  const double overlap = std::pow(weight / (4.0 / 3.0 * e_star * std::sqrt(kRadius_m)), 2.0 / 3.0);
  const ParticleId b =
      w.add_sphere({{0, 0, kRadius_m - overlap}, kRadius_m, id, {ref.v0_m_s, 0, 0}, {0, ref.spin0_rad_s, 0}});
  w.initialize();
  EXPECT_TRUE(w.advance(ref.duration_s)) << (w.error() ? w.error()->message : "");
  RollCase out = ref;
  out.x_m = w.position_m(b).x;
  out.v_m_s = w.velocity_m_s(b).x;
  out.spin_rad_s = w.angular_velocity_rad_s(b).y;
  return out;
}

void compare(const std::vector<RollCase>& cases, const char* what) {
  ASSERT_EQ(cases.size(), 3u) << what;
  for (const RollCase& ref : cases) {
    const RollCase mine = soilcal_run(ref);
    const double theta = std::atan(ref.tan_theta);
    std::printf("%s %s: x soilcal %.6e m, LIGGGHTS %.6e m; v %.4e / %.4e m/s; spin %.4e / %.4e rad/s\n", what,
                ref.name.c_str(), mine.x_m, ref.x_m, mine.v_m_s, ref.v_m_s, mine.spin_rad_s, ref.spin_rad_s);
    if (ref.name == "flat_stop") {
      const double stop_m = 7 * ref.v0_m_s * ref.v0_m_s / (10 * ref.mu_r * kG_m_s2);
      EXPECT_NEAR(mine.x_m / stop_m, 1.0, 0.01) << what;
      EXPECT_NEAR(mine.x_m / ref.x_m, 1.0, 0.01) << what;
      EXPECT_LT(std::abs(mine.v_m_s), 1e-6) << what << ": at rest for good";
    } else if (ref.name == "incline_rolls") {
      const double a = 5.0 / 7.0 * kG_m_s2 * (std::sin(theta) - ref.mu_r * std::cos(theta));
      EXPECT_NEAR(mine.v_m_s / (a * ref.duration_s), 1.0, 0.01) << what;
      EXPECT_NEAR(mine.x_m / (0.5 * a * ref.duration_s * ref.duration_s), 1.0, 0.01) << what;
      EXPECT_NEAR(mine.x_m / ref.x_m, 1.0, 0.01) << what;
      EXPECT_NEAR(mine.v_m_s / ref.v_m_s, 1.0, 0.01) << what;
    } else if (ref.name == "incline_holds") {
      // type A holds the sphere: it moves only by the tangential spring's static stretch,
      // m g sin(theta) / k_t = 2.0e-3 N / 4.1e4 N/m = 5e-8 m, and then stays. cdt (no at-rest
      // limit) chatters and creeps (0.7 um in 0.2 s, still at 3e-6 m/s).
      EXPECT_LT(std::abs(mine.x_m), 1e-7) << what;
      EXPECT_LT(std::abs(mine.v_m_s), 1e-9) << what;
      EXPECT_LT(std::abs(mine.spin_rad_s), 1e-6) << what;
    } else {
      ADD_FAILURE() << what << ": unknown case " << ref.name;
    }
  }
}

TEST(LiggghtsRolling, StoredReferenceAgreesAndTypeAHoldsBelowItsLimit) {
  compare(read_cases(std::string(SOILCAL_CORE_TEST_DATA) + "/liggghts_rolling.txt"), "stored");
}

TEST(LiggghtsRolling, LiveWhereLiggghtsIsInstalled) {
  if (std::system("command -v liggghts > /dev/null 2>&1") != 0) GTEST_SKIP() << "liggghts not installed";
  const std::string out = testing::TempDir() + "/soilcal_liggghts_rolling_live.txt";
  const std::string cmd = std::string("bash ") + SOILCAL_CORE_TEST_DATA + "/make_liggghts_rolling_reference.sh " + out +
                          " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  compare(read_cases(out), "live");
}

}  // namespace
}  // namespace soilcal::core
