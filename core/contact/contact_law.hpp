#pragma once
/// Composition of the contact parts into one law, after LAMMPS' granular pipeline:
///   geometry -> normal (Hertz | JKR) -> damping (Eqs. 4-5) -> tangential (Mindlin, capped at
///   mu_s |F_n,rep|) -> rolling (none | constant torque | EPSD).
/// The model combination is a template argument: the world picks it once per step (one switch
/// outside the loop) and the whole pipeline inlines into the pair loop. Per material pair, all
/// constants (E*, G*, damping factors, JKR constants) are precomputed in a `PairLaw`.

#include <cmath>

#include "core/contact/contact_types.hpp"
#include "core/contact/hertz_normal.hpp"
#include "core/contact/jkr_normal.hpp"
#include "core/contact/mindlin_tangential.hpp"
#include "core/contact/restitution_damping.hpp"
#include "core/contact/rolling_constant_torque.hpp"
#include "core/contact/rolling_epsd.hpp"
#include "core/material.hpp"

namespace soilcal::core {

enum class NormalModel { hertz, jkr };
enum class RollingModel { none, constant_torque, epsd };

/// The model combination of a scene (the same for all material pairs; the parameters differ).
struct ContactModels {
  NormalModel normal = NormalModel::hertz;
  JkrVariant jkr_variant = JkrVariant::edem;  ///< used when normal == jkr
  RollingModel rolling = RollingModel::constant_torque;
};

/// Constants of one material pair, computed once at set-up.
struct PairLaw {
  HertzNormalParams hertz;
  JkrNormalParams jkr;
  double effective_shear_modulus_Pa = 0.0;
  double normal_damping_factor = 0.0;      ///< c_n = factor sqrt(a m*)
  double tangential_damping_factor = 0.0;  ///< c_t = factor sqrt(a m*)
  double sliding_friction = 0.0;
  double rolling_friction = 0.0;
  double rolling_damping_ratio = 0.0;
  double max_gap_m = 0.0;  ///< how far apart (>= 0) two surfaces of this pair can still interact
};

/// Builds the constants of a pair; `max_effective_radius_m` bounds R* for the JKR reach.
inline PairLaw make_pair_law(const Material& a, const Material& b, const PairProperties& p, const ContactModels& models,
                             double max_effective_radius_m) {
  PairLaw law;
  const double e_star = effective_youngs_modulus_Pa(a, b);
  law.hertz.effective_youngs_modulus_Pa = e_star;
  law.effective_shear_modulus_Pa = effective_shear_modulus_Pa(a, b);
  const double beta = damping_beta(p.restitution);
  // Liu et al. 2023, Eqs. 4-5 with S_n = 2 E* a and S_t = 8 G* a
  law.normal_damping_factor = damping_factor(beta, 2.0 * e_star);
  law.tangential_damping_factor = damping_factor(beta, 8.0 * law.effective_shear_modulus_Pa);
  law.sliding_friction = p.sliding_friction;
  law.rolling_friction = p.rolling_friction;
  law.rolling_damping_ratio = p.rolling_damping_ratio;
  law.jkr = make_jkr_params(e_star, p.surface_energy_J_m2, models.jkr_variant);
  if (models.normal == NormalModel::jkr && p.surface_energy_J_m2 > 0.0) {
    law.max_gap_m = -jkr_critical_overlap_m(p.surface_energy_J_m2, max_effective_radius_m, e_star);
  }
  return law;
}

/// Everything the law needs to know about one contact, in body i's view (j may be a wall).
struct ContactInput {
  Vec3 normal{};           ///< unit normal from i to j
  double overlap_m = 0.0;  ///< r_i + r_j - distance (< 0: gap)
  double effective_radius_m = 0.0;
  double effective_mass_kg = 0.0;
  Vec3 velocity_m_s{};                 ///< velocity of i's contact point relative to j's
  Vec3 omega_rel_rad_s{};              ///< omega_i - omega_j (EPSD)
  double radius_i_m = 0.0;             ///< own radii (constant-torque rolling)
  double radius_j_m = 0.0;             ///< 0 for a wall
  double rolling_inertia_kg_m2 = 0.0;  ///< EPSD damper
  double dt_s = 0.0;
  double jkr_repulsion_factor = 0.0;  ///< 4 E*/(3 R*) if the caller has it (pair lists), else 0
};

/// What the law returns: forces and torques on body i (j receives the opposite force).
struct ContactOutput {
  bool in_contact = false;
  Vec3 force_N{};                       ///< total force on i
  Vec3 tangential_N{};                  ///< its tangential part (lever-arm torques are the caller's)
  Vec3 rolling_torque_Nm{};             ///< EPSD torque on i; j receives its negative
  double rolling_magnitude_i_Nm = 0.0;  ///< constant-torque magnitude for i (see rolling_constant_torque.hpp)
  double rolling_magnitude_j_Nm = 0.0;
  double normal_force_N = 0.0;  ///< elastic normal force (> 0 repulsive)
};

/// The parts after the normal force (damping, tangential spring, rolling) of a contact whose
/// normal result `nr` is in contact; `h` is read and updated.
template <RollingModel Rolling>
[[gnu::always_inline]] inline ContactOutput contact_forces(const PairLaw& law, const ContactInput& in,
                                                           const NormalResult& nr, ContactHistory& h) {
  ContactOutput out;
  out.in_contact = true;
  out.normal_force_N = nr.force_N;
  const Vec3& n = in.normal;
  const double vn = dot(in.velocity_m_s, n);  // > 0: approaching
  // Liu et al. 2023, Eq. 4: normal damping with S_n = 2 E* a
  const double root_am = std::sqrt(nr.contact_radius_m * in.effective_mass_kg);
  const double c_n = law.normal_damping_factor * root_am;
  const Vec3 f_normal = (-(nr.force_N + c_n * vn)) * n;

  // Liu et al. 2023, Eqs. 3 and 5: Mindlin spring k_t = S_t = 8 G* a and its damping
  Vec3 v_t = in.velocity_m_s - vn * n;
  const double k_t = 8.0 * law.effective_shear_modulus_Pa * nr.contact_radius_m;
  const double c_t = law.tangential_damping_factor * root_am;
  TangentialResult t = mindlin_tangential(n, v_t, h.shear_m, k_t, c_t, law.sliding_friction * nr.repulsive_N, in.dt_s);
  out.force_N = f_normal + t.force_N;
  out.tangential_N = t.force_N;
  h.shear_m = t.shear_m;
  h.sqrt_contact_radius = nr.sqrt_contact_radius;
  h.touched = nr.touched;
  h.active = true;

  if constexpr (Rolling == RollingModel::constant_torque) {
    out.rolling_magnitude_i_Nm = rolling_constant_torque_magnitude(law.rolling_friction, nr.repulsive_N, in.radius_i_m);
    out.rolling_magnitude_j_Nm = rolling_constant_torque_magnitude(law.rolling_friction, nr.repulsive_N, in.radius_j_m);
  } else if constexpr (Rolling == RollingModel::epsd) {
    RollingResult r = rolling_epsd(n, in.omega_rel_rad_s, h.roll_torque_Nm, law.rolling_friction, in.effective_radius_m,
                                   nr.secant_stiffness_N_m, nr.repulsive_N, law.rolling_damping_ratio,
                                   in.rolling_inertia_kg_m2, in.dt_s);
    out.rolling_torque_Nm = r.torque_Nm;
    h.roll_torque_Nm = r.spring_Nm;
  }
  return out;
}

/// Whether the normal law acts at this geometry (Hertz: overlap; JKR: jkr_in_reach).
template <NormalModel Normal>
[[gnu::always_inline]] inline bool normal_in_reach(const PairLaw& law, const ContactGeometry& g,
                                                   const ContactHistory& h) {
  if constexpr (Normal == NormalModel::hertz) {
    return g.overlap_m > 0.0;
  } else {
    return jkr_in_reach(law.jkr, g, h);
  }
}

/// One contact through the whole pipeline. `h` is read and updated (reset when out of contact).
template <NormalModel Normal, RollingModel Rolling>
[[gnu::always_inline]] inline ContactOutput resolve_contact(const PairLaw& law, const ContactInput& in,
                                                            ContactHistory& h) {
  const ContactGeometry g{in.overlap_m, in.effective_radius_m};
  NormalResult nr;
  if constexpr (Normal == NormalModel::hertz) {
    nr = hertz_normal(law.hertz, g);
  } else {
    nr = jkr_normal(
        law.jkr, g, h,
        in.jkr_repulsion_factor > 0.0 ? in.jkr_repulsion_factor : jkr_repulsion_factor(law.jkr, in.effective_radius_m));
  }
  if (!nr.in_contact) {
    if (h.active) h = ContactHistory{};
    return {};
  }
  return contact_forces<Rolling>(law, in, nr, h);
}

}  // namespace soilcal::core
