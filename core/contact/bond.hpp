#pragma once
/// Hertz-Mindlin with Bonding: the parallel bond of Potyondy & Cundall (2004) as EDEM has it
/// (Liu et al. 2023, Sec. 3.5, Eqs. 11-13). A bond is a cylinder of radius R_b glued between two spheres
/// at a chosen time; from then on its force and moment grow incrementally with the relative
/// motion (Liu et al. 2023, Eq. 11, with EDEM's / Potyondy's constants - the paper misprints two of them):
///   dF_n = -v_n S_n A_b dt,  dF_t = -v_t S_t A_b dt,
///   dM_n = -w_n S_t J dt,    dM_t = -w_t S_n (J/2) dt,
///   A_b = pi R_b^2,  J = pi R_b^4 / 2 (polar),  I = J / 2 (bending).
/// It breaks (Liu et al. 2023, Eqs. 12-13) when
///   sigma = max(F_n,tension, 0) / A_b + |M_t| R_b / I  > sigma_max   (cause: normal), or
///   tau   = |F_t| / A_b + |M_n| R_b / J                > tau_max     (cause: shear).
/// Compression does not count towards sigma (as Potyondy & Cundall's tensile strength: a bond
/// squeezed together cannot fail in tension). No bond damping (EDEM has none).

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/vec3.hpp"

namespace soilcal::core {

/// The five bond parameters of EDEM's "Hertz-Mindlin with Bonding" (Liu et al. 2023, Table 6).
struct BondProperties {
  double normal_stiffness_N_m3 = 0.0;      ///< S_n, normal stiffness per unit area, > 0
  double shear_stiffness_N_m3 = 0.0;       ///< S_t, shear stiffness per unit area, > 0
  double critical_normal_stress_Pa = 0.0;  ///< sigma_max, > 0 (inf: never breaks in tension)
  double critical_shear_stress_Pa = 0.0;   ///< tau_max, > 0 (inf: never breaks in shear)
  double disk_radius_m = 0.0;              ///< R_b, bonded disk radius, > 0
};

/// Throws std::invalid_argument naming the field and its allowed range.
void validate(const BondProperties& b);

/// Constants of one bond set, computed once at formation.
struct BondLaw {
  double area_m2 = 0.0;            ///< A_b = pi R_b^2
  double polar_moment_m4 = 0.0;    ///< J = pi R_b^4 / 2
  double bending_moment_m4 = 0.0;  ///< I = J / 2
  double normal_N_m = 0.0;         ///< k_n = S_n A_b
  double shear_N_m = 0.0;          ///< k_t = S_t A_b
  double twist_Nm_rad = 0.0;       ///< k_twist = S_t J
  double bend_Nm_rad = 0.0;        ///< k_bend = S_n I
  double disk_radius_m = 0.0;
  double critical_normal_stress_Pa = 0.0;
  double critical_shear_stress_Pa = 0.0;
};

inline BondLaw make_bond_law(const BondProperties& b) {
  BondLaw law;
  const double r = b.disk_radius_m;
  law.area_m2 = std::numbers::pi * r * r;
  law.polar_moment_m4 = 0.5 * std::numbers::pi * r * r * r * r;
  law.bending_moment_m4 = 0.5 * law.polar_moment_m4;
  law.normal_N_m = b.normal_stiffness_N_m3 * law.area_m2;
  law.shear_N_m = b.shear_stiffness_N_m3 * law.area_m2;
  // Potyondy & Cundall: twist with the shear stiffness and J, bending with the normal one and I
  // (the paper prints S_n for the twist and drops J from the bending - a typo)
  law.twist_Nm_rad = b.shear_stiffness_N_m3 * law.polar_moment_m4;
  law.bend_Nm_rad = b.normal_stiffness_N_m3 * law.bending_moment_m4;
  law.disk_radius_m = r;
  law.critical_normal_stress_Pa = b.critical_normal_stress_Pa;
  law.critical_shear_stress_Pa = b.critical_shear_stress_Pa;
  return law;
}

/// What a bond carries between steps, in the view of the body with the smaller stable id (i).
/// Seen from j, the vectors change sign and the scalars do not.
struct BondState {
  double normal_N = 0.0;  ///< F_n: > 0 tension (pulls the spheres together), < 0 compression
  Vec3 shear_N{};         ///< F_t: tangential force on i (in the current contact plane)
  double twist_Nm = 0.0;  ///< M_n: twisting moment on i about the normal n (i -> j)
  Vec3 bend_Nm{};         ///< M_t: bending moment on i (in the current contact plane)
};

/// Relative motion at the bond, in i's view.
struct BondInput {
  Vec3 normal{};            ///< unit normal from i to j
  Vec3 velocity_m_s{};      ///< velocity of i's bond point relative to j's (v_n > 0: approaching)
  Vec3 omega_rel_rad_s{};   ///< omega_i - omega_j
  double spin_rad_s = 0.0;  ///< mean spin of the pair about n, (omega_i + omega_j)/2 . n
  double dt_s = 0.0;
};

enum class BondBreak { none, normal, shear };

/// Force and moment of a bond on i (j receives their negatives; lever-arm torques are the
/// caller's), and the stresses of Eqs. 12-13.
struct BondResult {
  Vec3 force_N{};                     ///< total bond force on i
  Vec3 moment_Nm{};                   ///< twisting + bending moment on i
  double normal_stress_Pa = 0.0;      ///< sigma of Eq. 12
  double shear_stress_Pa = 0.0;       ///< tau of Eq. 13
  BondBreak broke = BondBreak::none;  ///< broken this step: force and moment are zero
};

/// A tangential vector carried into the current contact plane: projected on it (length kept,
/// as the Mindlin spring) and turned about n with the pair's mean spin, so a pair rotating as a
/// rigid body carries its shear force and bending moment along.
[[gnu::always_inline]] inline Vec3 carry_tangential(const Vec3& v, const Vec3& n, double turn_rad) {
  const double old2 = norm_squared(v);
  if (!(old2 > 0.0)) return v;
  Vec3 t = v - dot(v, n) * n;
  const double new2 = norm_squared(t);
  if (!(new2 > 0.0)) return {};
  t *= std::sqrt(old2 / new2);
  if (turn_rad == 0.0) return t;
  // Rodrigues for a vector normal to the axis
  return std::cos(turn_rad) * t + std::sin(turn_rad) * cross(n, t);
}

struct BondStresses {
  double normal_Pa = 0.0;  ///< sigma of Liu et al. 2023, Eq. 12
  double shear_Pa = 0.0;   ///< tau of Liu et al. 2023, Eq. 13
};

/// Paper Eqs. 12-13 (2 |M_t| R_b / J = |M_t| R_b / I); compression does not count towards sigma.
inline BondStresses bond_stresses(const BondLaw& law, const BondState& s) {
  const double rb = law.disk_radius_m;
  return {std::max(s.normal_N, 0.0) / law.area_m2 + norm(s.bend_Nm) * rb / law.bending_moment_m4,
          norm(s.shear_N) / law.area_m2 + std::abs(s.twist_Nm) * rb / law.polar_moment_m4};
}

/// One step of a bond (Liu et al. 2023, Eqs. 11-13). Updates `s`; on breakage the result is zero.
[[gnu::always_inline]] inline BondResult update_bond(const BondLaw& law, const BondInput& in, BondState& s) {
  BondResult r;
  const Vec3& n = in.normal;
  const double dt = in.dt_s;
  const double turn = in.spin_rad_s * dt;
  // Liu et al. 2023, Eq. 11, in i's view: the increments oppose the relative motion
  const double v_n = dot(in.velocity_m_s, n);
  const Vec3 v_t = in.velocity_m_s - v_n * n;
  const double w_n = dot(in.omega_rel_rad_s, n);
  const Vec3 w_t = in.omega_rel_rad_s - w_n * n;
  s.normal_N -= law.normal_N_m * v_n * dt;  // approaching (v_n > 0) lowers the tension
  s.shear_N = carry_tangential(s.shear_N, n, turn) - (law.shear_N_m * dt) * v_t;
  s.twist_Nm -= law.twist_Nm_rad * w_n * dt;
  s.bend_Nm = carry_tangential(s.bend_Nm, n, turn) - (law.bend_Nm_rad * dt) * w_t;

  const BondStresses st = bond_stresses(law, s);
  r.normal_stress_Pa = st.normal_Pa;
  r.shear_stress_Pa = st.shear_Pa;
  const double over_n = r.normal_stress_Pa / law.critical_normal_stress_Pa;
  const double over_t = r.shear_stress_Pa / law.critical_shear_stress_Pa;
  if (over_n > 1.0 || over_t > 1.0) [[unlikely]] {
    r.broke = over_n >= over_t ? BondBreak::normal : BondBreak::shear;
    return r;
  }
  r.force_N = s.normal_N * n + s.shear_N;  // tension pulls i towards j (+n)
  r.moment_Nm = s.twist_Nm * n + s.bend_Nm;
  return r;
}

/// Elastic energy stored in a bond (its four linear springs).
inline double bond_elastic_energy_J(const BondLaw& law, const BondState& s) {
  return 0.5 * (s.normal_N * s.normal_N / law.normal_N_m + norm_squared(s.shear_N) / law.shear_N_m +
                s.twist_Nm * s.twist_Nm / law.twist_Nm_rad + norm_squared(s.bend_Nm) / law.bend_Nm_rad);
}

}  // namespace soilcal::core
