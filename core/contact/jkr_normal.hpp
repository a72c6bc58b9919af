#pragma once
/// JKR normal force with surface energy gamma (Johnson, Kendall & Roberts 1971), written as in
/// Liu et al. 2023, Eqs. 1-2 (EDEM's "Hertz-Mindlin with JKR"):
///   F     = 4 E* a^3 / (3 R*) - 4 sqrt(pi gamma E* a^3)        (Eq. 1)
///   delta = a^2 / R* - sqrt(4 pi gamma a / E*)                 (Eq. 2)
/// Eq. 1's gamma is half the textbook work of adhesion w, so the pull-off force is 3 pi gamma R*.
///
/// Two variants:
/// - `edem`: one curve for loading and unloading; the force acts across a gap down to the
///   critical separation delta_c, the turning point of Eq. 2 (the last separation where Eq. 2
///   has a root): delta_c = -3 (pi^2 gamma^2 R* / (16 E*^2))^(1/3).
///   (EDEM's manual prints a_c = [9 pi gamma R*^2 / (2 E*) (3/4 - 1/sqrt 2)]^(1/3), which gives a
///   5.6% smaller gap; we keep the exact end of the curve.)
/// - `hysteretic` (LAMMPS `jkr`): no force on approach until touch (delta >= 0); once touched the
///   neck holds until delta_b = -(3 pi^2 gamma^2 R* / (16 E*^2))^(1/3), the point of minimum force.
///
/// The contact radius is the exact (largest) root of Eq. 2. With s = sqrt(a), Eq. 2 times R* is
/// the quartic f(s) = s^4 - c R* s - delta R* = 0, c = sqrt(4 pi gamma / E*), convex for s > 0.
/// It is solved by Halley steps (cubic convergence, one division each) warm-started from the
/// contact's previous s, or from the upper bound s = (c R*)^(1/3) + (max(delta,0) R*)^(1/4)
/// (where f >= 0) when the warm start is not right of the minimum s_m (4 s_m^3 = c R*).
/// (Ferrari's closed form needs a cbrt and two nested square roots that cancel near delta_c:
/// slower than two warm Halley steps and less accurate near the end of the curve.)

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/contact/contact_types.hpp"

namespace soilcal::core {

enum class JkrVariant { edem, hysteretic };

/// Per-pair constants of the JKR normal force, derived once by `make_jkr_params`.
struct JkrNormalParams {
  double effective_youngs_modulus_Pa = 0.0;  ///< E*
  double surface_energy_J_m2 = 0.0;          ///< gamma of Eq. 1
  JkrVariant variant = JkrVariant::edem;
  double c = 0.0;              ///< sqrt(4 pi gamma / E*), Eq. 2
  double adhesion = 0.0;       ///< 4 sqrt(pi gamma E*), Eq. 1
  double critical_gap3 = 0.0;  ///< (-delta_c)^3 / R* = 27/256 c^4
  double break_gap3 = 0.0;     ///< (-delta_b)^3 / R* = 3 pi^2 gamma^2 / (16 E*^2)
};

inline JkrNormalParams make_jkr_params(double effective_youngs_modulus_Pa, double surface_energy_J_m2,
                                       JkrVariant variant) {
  constexpr double pi = std::numbers::pi;
  JkrNormalParams p;
  p.effective_youngs_modulus_Pa = effective_youngs_modulus_Pa;
  p.surface_energy_J_m2 = surface_energy_J_m2;
  p.variant = variant;
  const double e = effective_youngs_modulus_Pa, g = surface_energy_J_m2;
  p.c = std::sqrt(4.0 * pi * g / e);
  p.adhesion = 4.0 * std::sqrt(pi * g * e);
  // turning point of Eq. 2: 4 s^3 = c R*, delta_c = -3/4 c s  =>  (-delta_c)^3 = 27/256 c^4 R*
  p.critical_gap3 = 27.0 / 256.0 * p.c * p.c * p.c * p.c;
  // LAMMPS break point at the force minimum a^3 = 9 pi gamma R*^2 / (4 E*)
  p.break_gap3 = 3.0 * pi * pi * g * g / (16.0 * e * e);
  return p;
}

/// Upper bound of the largest root of s^4 - q s - p (f >= 0 there): the cold start.
inline double jkr_root_upper_bound(double q, double p) {
  return std::cbrt(q) + (p > 0.0 ? std::sqrt(std::sqrt(p)) : 0.0);
}

/// Whether `warm` lies right of the quartic's minimum s_m (4 s_m^3 = q), where the iteration
/// converges to the largest root.
[[gnu::always_inline]] inline bool jkr_warm_start_usable(double q, double warm) {
  return warm > 0.0 && 4.0 * warm * warm * warm > q;
}

/// One Halley step for f(s) = s^4 - q s - p (Halley 1694; Press et al., Numerical Recipes,
/// Sec. 9.4): ds = 2 f f' / (2 f'^2 - f f''), cubic convergence, one division. The denominator
/// is kept >= f'^2 so that a start far right of the root moves at most two Newton steps.
/// Returns the step (s_next = s - ds); !(f' > 0) only at the double root delta = delta_c.
[[gnu::always_inline]] inline double jkr_halley_step(double q, double p, double s) {
  const double s2 = s * s;
  const double f = s2 * s2 - q * s - p;
  const double fp = 4.0 * s2 * s - q;
  const double fpp = 12.0 * s2;
  const double fp2 = fp * fp;
  const double den = std::max(2.0 * fp2 - f * fpp, fp2);
  return fp > 0.0 ? 2.0 * f * fp / den : 0.0;
}

/// Halley's error after a step ds is ~1.25 (ds/s)^3 relative right of the minimum, so a step
/// below 1e-5 s leaves ~1e-15 s: stop there (a tighter test would spin on rounding noise).
inline constexpr double kJkrHalleyTolerance = 1e-8;

/// Halley steps from s until a step is below the tolerance, at most `steps` of them.
[[gnu::always_inline]] inline double jkr_halley_refine(double q, double p, double s, int steps) {
  for (int k = 0; k < steps; ++k) {
    const double ds = jkr_halley_step(q, p, s);
    s -= ds;
    if (std::abs(ds) <= kJkrHalleyTolerance * s) break;
  }
  return s;
}

/// Steps of jkr_sqrt_contact_radius: the first, then at most this many until one is small.
inline constexpr int kJkrMaxRefineSteps = 40;

/// Largest root s = sqrt(a) of s^4 - q s - p = 0 with q = c R* > 0, p = delta R*; `warm` is the
/// previous step's root (0 if none). The caller guarantees a root exists (delta >= delta_c).
/// Two Halley steps always (a warm start is within 1e-2 of the root for >99.9 % of the rig's
/// contacts, which two steps leave at rounding), more only while the step is still large.
[[gnu::always_inline]] inline double jkr_sqrt_contact_radius(double q, double p, double warm) {
  double s = jkr_warm_start_usable(q, warm) ? warm : jkr_root_upper_bound(q, p);
  s -= jkr_halley_step(q, p, s);
  return jkr_halley_refine(q, p, s, kJkrMaxRefineSteps);
}

/// 4 E* / (3 R*): the repulsive term of Liu et al. 2023, Eq. 1 is this times a^3.
inline double jkr_repulsion_factor(const JkrNormalParams& p, double effective_radius_m) {
  return 4.0 * p.effective_youngs_modulus_Pa / (3.0 * effective_radius_m);
}

/// Whether Eqs. 1-2 act at this overlap: in contact, or across a gap short of delta_c (edem), or
/// short of delta_b once touched (hysteretic).
[[gnu::always_inline]] inline bool jkr_in_reach(const JkrNormalParams& p, const ContactGeometry& g,
                                                const ContactHistory& previous) {
  const double delta = g.overlap_m, rs = g.effective_radius_m;
  if (delta >= 0.0) return true;
  const double gap3 = -delta * delta * delta;
  if (p.variant == JkrVariant::edem) return gap3 <= p.critical_gap3 * rs;  // beyond delta_c: Eq. 2 has no root
  return previous.touched && gap3 <= p.break_gap3 * rs;  // approaching without touch, or the neck broke
}

/// The force of Liu et al. 2023, Eq. 1 at the root s = sqrt(a) of Eq. 2 (jkr_sqrt_contact_radius).
[[gnu::always_inline]] inline NormalResult jkr_normal_at_root(const JkrNormalParams& p, double s, double four_e_3r) {
  NormalResult r;
  const double s3 = s * s * s;
  const double a = s * s;
  // Liu et al. 2023, Eq. 1 with a^3 = s^6 and sqrt(a^3) = s^3
  r.in_contact = true;
  r.repulsive_N = four_e_3r * s3 * s3;
  r.force_N = r.repulsive_N - p.adhesion * s3;
  r.contact_radius_m = a;
  r.secant_stiffness_N_m = (4.0 / 3.0) * p.effective_youngs_modulus_Pa * a;
  r.sqrt_contact_radius = s;
  r.touched = true;
  return r;
}

/// JKR normal force (Liu et al. 2023, Eqs. 1-2). `previous` carries the warm start and the hysteretic state;
/// `four_e_3r` is jkr_repulsion_factor(p, R*) (a pair loop computes it once per rebuild).
[[gnu::always_inline]] inline NormalResult jkr_normal(const JkrNormalParams& p, const ContactGeometry& g,
                                                      const ContactHistory& previous, double four_e_3r) {
  if (!jkr_in_reach(p, g, previous)) return {};
  const double rs = g.effective_radius_m;
  const double s = jkr_sqrt_contact_radius(p.c * rs, g.overlap_m * rs, previous.sqrt_contact_radius);
  return jkr_normal_at_root(p, s, four_e_3r);
}

[[gnu::always_inline]] inline NormalResult jkr_normal(const JkrNormalParams& p, const ContactGeometry& g,
                                                      const ContactHistory& previous) {
  return jkr_normal(p, g, previous, jkr_repulsion_factor(p, g.effective_radius_m));
}

/// Pull-off force of Eq. 1 (its minimum over a): 3 pi gamma R*.
inline double jkr_pull_off_force_N(double surface_energy_J_m2, double effective_radius_m) {
  return 3.0 * std::numbers::pi * surface_energy_J_m2 * effective_radius_m;
}

/// Overlap at zero force (Eqs. 1-2 with F = 0): delta_0 = (3 pi^2 gamma^2 R* / E*^2)^(1/3).
inline double jkr_zero_load_overlap_m(double surface_energy_J_m2, double effective_radius_m,
                                      double effective_youngs_modulus_Pa) {
  const double g = surface_energy_J_m2, e = effective_youngs_modulus_Pa;
  return std::cbrt(3.0 * std::numbers::pi * std::numbers::pi * g * g * effective_radius_m / (e * e));
}

/// Contact radius at zero force (Eq. 1 with F = 0): a0 = (9 pi gamma R*^2 / E*)^(1/3).
inline double jkr_zero_load_contact_radius_m(double surface_energy_J_m2, double effective_radius_m,
                                             double effective_youngs_modulus_Pa) {
  return std::cbrt(9.0 * std::numbers::pi * surface_energy_J_m2 * effective_radius_m * effective_radius_m /
                   effective_youngs_modulus_Pa);
}

/// Critical separation (turning point of Eq. 2): delta_c = -3 (pi^2 gamma^2 R* / (16 E*^2))^(1/3).
inline double jkr_critical_overlap_m(double surface_energy_J_m2, double effective_radius_m,
                                     double effective_youngs_modulus_Pa) {
  const double g = surface_energy_J_m2, e = effective_youngs_modulus_Pa;
  return -3.0 * std::cbrt(std::numbers::pi * std::numbers::pi * g * g * effective_radius_m / (16.0 * e * e));
}

/// LAMMPS' break point of the hysteretic variant: delta_b = -(3 pi^2 gamma^2 R* / (16 E*^2))^(1/3).
inline double jkr_hysteretic_break_overlap_m(double surface_energy_J_m2, double effective_radius_m,
                                             double effective_youngs_modulus_Pa) {
  const double g = surface_energy_J_m2, e = effective_youngs_modulus_Pa;
  return -std::cbrt(3.0 * std::numbers::pi * std::numbers::pi * g * g * effective_radius_m / (16.0 * e * e));
}

}  // namespace soilcal::core
