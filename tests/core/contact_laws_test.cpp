// Unit checks of the material mixing rules and the pure contact parts against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/contact/contact_law.hpp"
#include "core/contact/jkr_normal.hpp"
#include "core/material.hpp"
#include "core/time_step.hpp"

namespace soilcal::core {
namespace {

constexpr double pi = std::numbers::pi;

Material soil() { return {"soil", 8.4e7, 0.4, 2650.0}; }  // Liu et al. 2023, Table 6: G = 3e7, nu = 0.4
Material steel() { return {"steel", 2.1e11, 0.3, 7850.0}; }

TEST(PairProperties, EffectiveModulusUsesEachMaterialsOwnPoisson) {
  const Material a = soil(), b = steel();
  const double expected = 1.0 / ((1 - 0.16) / 8.4e7 + (1 - 0.09) / 2.1e11);
  EXPECT_NEAR(effective_youngs_modulus_Pa(a, b), expected, 1e-9 * expected);
  // identical materials: E* = E / (2 (1 - nu^2))
  EXPECT_NEAR(effective_youngs_modulus_Pa(a, a), 8.4e7 / (2 * 0.84), 1e-6);
  // G*: 1/G* = (2 - nu)/G per side, G = E/(2(1+nu)) = 3e7 for the paper's soil
  EXPECT_NEAR(shear_modulus_Pa(a), 3e7, 1e-6);
  EXPECT_NEAR(effective_shear_modulus_Pa(a, a), 3e7 / (2 * (2 - 0.4)), 1e-6);
}

TEST(PairProperties, RadiusMassAndBeta) {
  EXPECT_DOUBLE_EQ(effective_radius_m(0.002, 0.002), 0.001);
  EXPECT_DOUBLE_EQ(effective_radius_m(0.002, INFINITY), 0.002);
  EXPECT_DOUBLE_EQ(effective_mass_kg(2.0, 2.0), 1.0);
  EXPECT_DOUBLE_EQ(effective_mass_kg(2.0, INFINITY), 2.0);
  const double l = std::log(0.2);
  EXPECT_NEAR(damping_beta(0.2), l / std::sqrt(l * l + pi * pi), 1e-15);
  EXPECT_EQ(damping_beta(1.0), 0.0);
  EXPECT_LT(damping_beta(0.5), 0.0);
}

TEST(PairProperties, ValidationNamesFieldAndRange) {
  Material m = soil();
  m.poisson_ratio = 0.7;
  try {
    validate(m);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("poisson_ratio"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("(-1, 0.5)"), std::string::npos);
  }
  PairProperties p;
  p.restitution = 0.0;
  EXPECT_THROW(validate(p, "soil-soil"), std::invalid_argument);
}

TEST(TimeSteps, HertzContactTimeClosedForm) {
  // 2.868 (m*^2 / (R* E*^2 v))^(1/5)
  const double t = hertz_contact_time_s(1e-3, 1e-3, 1e8, 1.0);
  EXPECT_NEAR(t, 2.868 * std::pow(1e-6 / (1e-3 * 1e16 * 1.0), 0.2), 1e-15);
}

TEST(HertzNormal, ForceAndStiffness) {
  const HertzNormalParams p{5e6};
  const NormalResult r = hertz_normal(p, {1e-5, 1e-3});
  ASSERT_TRUE(r.in_contact);
  EXPECT_NEAR(r.force_N, 4.0 / 3.0 * 5e6 * std::sqrt(1e-3) * std::pow(1e-5, 1.5), 1e-12);
  EXPECT_NEAR(r.contact_radius_m, std::sqrt(1e-8), 1e-18);
  EXPECT_FALSE(hertz_normal(p, {-1e-9, 1e-3}).in_contact);
}

// paper's surface energy 0.33 J/m^2, soil E* and R* = 1 mm
struct JkrCase {
  double e_star = 8.4e7 / (2 * 0.84);
  double gamma = 0.33;
  double r_star = 1e-3;
};

TEST(JkrNormal, ExactRootOfEquation2) {
  const JkrCase c;
  const JkrNormalParams p = make_jkr_params(c.e_star, c.gamma, JkrVariant::edem);
  for (double delta : {-8.9e-7, -5e-7, 0.0, 1e-7, 1e-6, 1e-5, 1e-4}) {
    const NormalResult r = jkr_normal(p, {delta, c.r_star}, {});
    ASSERT_TRUE(r.in_contact) << delta;
    const double a = r.contact_radius_m;
    // Liu et al. 2023, Eq. 2 back-substituted
    const double delta_back = a * a / c.r_star - std::sqrt(4 * pi * c.gamma * a / c.e_star);
    EXPECT_NEAR(delta_back, delta, 1e-12 * std::max(1e-6, std::abs(delta))) << delta;
    // Liu et al. 2023, Eq. 1
    const double f = 4 * c.e_star * a * a * a / (3 * c.r_star) - 4 * std::sqrt(pi * c.gamma * c.e_star * a * a * a);
    EXPECT_NEAR(r.force_N, f, 1e-9 * std::abs(f) + 1e-15) << delta;
    // warm start from a nearby contact radius gives the same root
    ContactHistory h;
    h.sqrt_contact_radius = std::sqrt(a) * 1.001;
    EXPECT_NEAR(jkr_normal(p, {delta, c.r_star}, h).contact_radius_m, a, 1e-12 * a);
  }
}

TEST(JkrNormal, PullOffForceIs3PiGammaR) {
  const JkrCase c;
  const JkrNormalParams p = make_jkr_params(c.e_star, c.gamma, JkrVariant::edem);
  const double delta_c = jkr_critical_overlap_m(c.gamma, c.r_star, c.e_star);
  double f_min = 0.0;
  ContactHistory h;
  for (int k = 0; k <= 200000; ++k) {  // retract from 2 delta_0 down to delta_c
    const double delta =
        2 * jkr_zero_load_overlap_m(c.gamma, c.r_star, c.e_star) * (1 - k / 200000.0) + delta_c * (k / 200000.0);
    const NormalResult r = jkr_normal(p, {delta, c.r_star}, h);
    ASSERT_TRUE(r.in_contact);
    h.sqrt_contact_radius = r.sqrt_contact_radius;
    f_min = std::min(f_min, r.force_N);
  }
  const double pull_off = jkr_pull_off_force_N(c.gamma, c.r_star);
  EXPECT_NEAR(pull_off, 3 * pi * 0.33 * 1e-3, 1e-15);
  EXPECT_NEAR(-f_min, pull_off, 1e-3 * pull_off);  // sampled minimum, well within 1%
}

TEST(JkrNormal, ZeroLoadOverlapAndCriticalSeparation) {
  const JkrCase c;
  const JkrNormalParams p = make_jkr_params(c.e_star, c.gamma, JkrVariant::edem);
  const double d0 = jkr_zero_load_overlap_m(c.gamma, c.r_star, c.e_star);
  const NormalResult r0 = jkr_normal(p, {d0, c.r_star}, {});
  EXPECT_NEAR(r0.force_N, 0.0, 1e-9 * jkr_pull_off_force_N(c.gamma, c.r_star));
  EXPECT_NEAR(r0.contact_radius_m, std::cbrt(9 * pi * c.gamma * c.r_star * c.r_star / c.e_star),
              1e-9 * r0.contact_radius_m);
  const double dc = jkr_critical_overlap_m(c.gamma, c.r_star, c.e_star);
  // just inside delta_c Eq. 2 has a root at a_c = (pi gamma R*^2 / (4 E*))^(1/3); just outside none
  const NormalResult rc = jkr_normal(p, {dc * (1 - 1e-9), c.r_star}, {});
  ASSERT_TRUE(rc.in_contact);
  EXPECT_NEAR(rc.contact_radius_m, std::cbrt(pi * c.gamma * c.r_star * c.r_star / (4 * c.e_star)),
              1e-3 * rc.contact_radius_m);
  EXPECT_FALSE(jkr_normal(p, {dc * (1 + 1e-9), c.r_star}, {}).in_contact);
}

TEST(JkrNormal, HystereticVariantLikeLammps) {
  const JkrCase c;
  const JkrNormalParams p = make_jkr_params(c.e_star, c.gamma, JkrVariant::hysteretic);
  // approach: no force across a gap until touch
  EXPECT_FALSE(jkr_normal(p, {-1e-7, c.r_star}, {}).in_contact);
  ContactHistory touched;
  touched.touched = true;
  const double db = jkr_hysteretic_break_overlap_m(c.gamma, c.r_star, c.e_star);
  const NormalResult r = jkr_normal(p, {db * (1 - 1e-9), c.r_star}, touched);
  ASSERT_TRUE(r.in_contact);
  // the LAMMPS break point is the force minimum: F = -3 pi gamma R*
  EXPECT_NEAR(r.force_N, -jkr_pull_off_force_N(c.gamma, c.r_star), 1e-6 * jkr_pull_off_force_N(c.gamma, c.r_star));
  EXPECT_FALSE(jkr_normal(p, {db * (1 + 1e-9), c.r_star}, touched).in_contact);
}

// The engine's former root finder (Newton on the same quartic until the step is below 1e-8 s),
// run in long double as the reference for the Halley iteration of jkr_normal.hpp.
long double newton_reference_root(long double q, long double p) {
  long double s = std::cbrt(q) + (p > 0 ? std::sqrt(std::sqrt(p)) : 0.0L);
  for (int k = 0; k < 200; ++k) {
    const long double s2 = s * s, f = s2 * s2 - q * s - p, fp = 4 * s2 * s - q;
    if (!(fp > 0)) break;
    const long double ds = f / fp;
    s -= ds;
    if (std::abs(ds) <= 1e-19L * s) break;
  }
  return s;
}

TEST(JkrNormal, HalleyRootMatchesNewtonOverTheWholeCurve) {
  const JkrCase c;
  const JkrNormalParams p = make_jkr_params(c.e_star, c.gamma, JkrVariant::edem);
  const double q = p.c * c.r_star, dc = jkr_critical_overlap_m(c.gamma, c.r_star, c.e_star);
  const double d0 = jkr_zero_load_overlap_m(c.gamma, c.r_star, c.e_star);
  // the curve from just inside delta_c (-0.825 delta_0) through the pull-off point (s^3 = 3 q / 4) and zero load
  // to 100 delta_0; cold starts and warm starts 1e-1 .. 1e-7 off on either side
  std::vector<double> deltas;
  for (double rel : {1e-8, 1e-7, 1e-6, 1e-4, 1e-2, 0.3, 0.7}) deltas.push_back(dc * (1 - rel));
  for (double x = -0.8; x <= 100.0; x += 0.37) deltas.push_back(x * d0);
  const long double pull_off_s = std::cbrt(0.75L * q);
  deltas.push_back(
      static_cast<double>((pull_off_s * pull_off_s * pull_off_s * pull_off_s - q * pull_off_s) / c.r_star));
  int checked = 0;
  for (double delta : deltas) {
    const double pr = delta * c.r_star;
    const long double ref = newton_reference_root(q, pr);
    const auto rel = [&](double s) { return static_cast<double>(std::abs((s - ref) / ref)); };
    EXPECT_LT(rel(jkr_sqrt_contact_radius(q, pr, 0.0)), 1e-12) << "cold, delta/d0 " << delta / d0;
    for (double off : {1e-1, 1e-3, 1e-5, 1e-7})
      for (double sign : {-1.0, 1.0}) {
        const double warm = static_cast<double>(ref) * (1 + sign * off);
        EXPECT_LT(rel(jkr_sqrt_contact_radius(q, pr, warm)), 1e-12)
            << "warm " << sign * off << ", delta/d0 " << delta / d0;
        ++checked;
      }
  }
  EXPECT_GT(checked, 2000);
  // at the end of the curve (the double root) both methods are limited by the conditioning,
  // ~sqrt(eps (delta - delta_c) / delta_c): still below 1e-9 at 1e-10 relative from it
  const double near_end = dc * (1 - 1e-10);
  const long double ref = newton_reference_root(q, near_end * c.r_star);
  EXPECT_LT(std::abs((jkr_sqrt_contact_radius(q, near_end * c.r_star, 0.0) - ref) / ref), 1e-9);
}

TEST(MindlinTangential, CoulombCapAndRotation) {
  const Vec3 n{0, 0, 1};
  // spring within the cap: F = -k xi - c v
  TangentialResult t = mindlin_tangential(n, {1e-3, 0, 0}, {1e-6, 0, 0}, 1e4, 0.5, 1.0, 1e-4);
  EXPECT_NEAR(t.force_N.x, -1e4 * (1e-6 + 1e-7) - 0.5e-3, 1e-12);
  EXPECT_FALSE(t.sliding);
  // beyond the cap: |F| = mu F_n, spring shortened to match
  t = mindlin_tangential(n, {0, 0, 0}, {1e-3, 0, 0}, 1e4, 0.5, 1.0, 1e-4);
  EXPECT_TRUE(t.sliding);
  EXPECT_NEAR(norm(t.force_N), 1.0, 1e-12);
  EXPECT_NEAR(t.shear_m.x, 1e-4, 1e-15);
  // a spring with a normal component is rotated into the plane, length kept
  t = mindlin_tangential(n, {0, 0, 0}, {3e-7, 0, 4e-7}, 1e4, 0.0, 1.0, 1e-4);
  EXPECT_NEAR(t.shear_m.z, 0.0, 1e-20);
  EXPECT_NEAR(norm(t.shear_m), 5e-7, 1e-18);
}

TEST(RollingConstantTorque, LimitedSoItCannotReverseSpin) {
  // large magnitude, tiny spin: torque stops the spin in one step, no more
  const Vec3 w{0, 2e-3, 0};
  const Vec3 tau = limited_rolling_torque(1.0, w, 1e-6, 1e-4);
  EXPECT_NEAR(tau.y, -1e-6 * 2e-3 / 1e-4, 1e-18);
  // normal spin: the EDEM torque -mu_r F_n R omega/|omega|
  EXPECT_NEAR(limited_rolling_torque(1e-4, {0, 10, 0}, 1e-6, 1e-4).y, -1e-4, 1e-18);
  EXPECT_NEAR(rolling_constant_torque_magnitude(0.2, 3.0, 0.01), 0.006, 1e-15);
}

TEST(RollingEpsd, SpringThenPlasticLimit) {
  const Vec3 n{0, 0, 1};
  RollingResult r = rolling_epsd(n, {0, 1, 0}, {}, 0.2, 1e-3, 1e4, 1.0, 0.0, 1e-9, 1e-5);
  const double kr = 2.25 * 1e4 * 0.04 * 1e-6;
  EXPECT_NEAR(r.spring_Nm.y, -kr * 1e-5, 1e-18);
  r = rolling_epsd(n, {0, 1e6, 0}, {}, 0.2, 1e-3, 1e4, 1.0, 0.0, 1e-9, 1e-5);
  EXPECT_NEAR(norm(r.spring_Nm), 0.2 * 1e-3 * 1.0, 1e-15);  // capped at mu_r R_r F_n
}

}  // namespace
}  // namespace soilcal::core
