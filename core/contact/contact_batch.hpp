#pragma once
/// A batch of pairs in reach, in structure-of-arrays form, and the contact pipeline over it in
/// one loop the compiler vectorises (performance-notes item 6: SIMD over a compacted list of
/// touching pairs, as GROMACS' cluster pairs and LAMMPS' INTEL package do). The pair loop
/// (world_forces.cpp) gathers the pairs in reach of one material pair into the batch, calls
/// `resolve_batch`, and scatters the forces, torques and histories back.
///
/// The laws are the headers of core/contact/ composed by contact_law.hpp; only the JKR root is
/// solved in a pass of its own (two Halley steps for every pair, vectorised, then the rare pairs
/// that need more steps or a cold start one by one), so that the force loop has no inner loop.
///
/// Both passes are always inlined: the engine calls them only through contact_kernels.hpp, which
/// compiles them once per instruction set (each copy must be its caller's, never a shared
/// out-of-line one).

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "core/contact/contact_law.hpp"

// The batch's arrays do not alias: tell GCC so that it need not check at run time.
#if defined(__GNUC__) && !defined(__clang__)
#define SOILCAL_SIMD _Pragma("GCC ivdep")
#else
#define SOILCAL_SIMD
#endif

namespace soilcal::core {

/// Three components of a vector per pair.
template <std::size_t N>
struct Soa3 {
  alignas(64) double x[N];
  alignas(64) double y[N];
  alignas(64) double z[N];
  [[gnu::always_inline]] Vec3 get(std::size_t k) const { return {x[k], y[k], z[k]}; }
  [[gnu::always_inline]] void set(std::size_t k, const Vec3& v) {
    x[k] = v.x;
    y[k] = v.y;
    z[k] = v.z;
  }
};

struct ContactBatch {
  static constexpr std::size_t kCapacity = 64;  ///< ~21 KB: stays in L1 between the passes
  std::size_t size = 0;
  // where each pair goes back to (the pair loop's)
  std::uint32_t entry[kCapacity], row[kCapacity], other[kCapacity];
  // input: centre distance d (i to j) and |d|, overlap, radii, the pair's constants, velocities
  Soa3<kCapacity> d;
  alignas(64) double distance_m[kCapacity];
  alignas(64) double overlap_m[kCapacity];
  alignas(64) double radius_i_m[kCapacity];
  alignas(64) double radius_j_m[kCapacity];
  alignas(64) double lever_i_m[kCapacity];  ///< centre to contact point: r - overlap / 2 (a wall: to its surface)
  alignas(64) double lever_j_m[kCapacity];  ///< 0 for a wall
  alignas(64) double effective_radius_m[kCapacity];
  alignas(64) double effective_mass_kg[kCapacity];
  alignas(64) double rolling_inertia_kg_m2[kCapacity];
  alignas(64) double jkr_repulsion_factor[kCapacity];
  Soa3<kCapacity> dv;     ///< v_i - v_j
  Soa3<kCapacity> lever;  ///< l_i w_i + l_j w_j: the spin part of the contact point's velocity is lever x n
  Soa3<kCapacity> omega_rel;
  // history in and out
  Soa3<kCapacity> shear;
  Soa3<kCapacity> roll;
  alignas(64) double sqrt_contact_radius[kCapacity];  ///< in: the warm start; out: the JKR root
  alignas(64) double root[kCapacity];                 ///< solve_jkr_roots' result
  /// per pair: 0 the two vectorised Halley steps settled the root, 1 more steps needed, 2 the
  /// warm start was no use (a cold start)
  alignas(64) std::uint8_t unsettled[kCapacity];
  // output
  Soa3<kCapacity> force;     ///< on i (j receives the opposite)
  Soa3<kCapacity> torque_i;  ///< lever-arm and rolling torque on i
  Soa3<kCapacity> torque_j;
  alignas(64) double rolling_i_Nm[kCapacity];  ///< constant-torque magnitudes
  alignas(64) double rolling_j_Nm[kCapacity];
};

/// The JKR roots of the batch (jkr_normal.hpp): the same steps as jkr_sqrt_contact_radius, two
/// Halley steps for every pair in one vectorised loop that also marks the pairs it did not
/// settle; then those alone through the scalar steps: a warm start that was no use starts again
/// cold, a second step still large goes on from where the loop stopped (the steps the scalar
/// function would take next, so the same bits).
[[gnu::always_inline]] inline void solve_jkr_roots(const JkrNormalParams& p, ContactBatch& b) {
  const std::size_t n = b.size;
  const double c = p.c;
  SOILCAL_SIMD
  for (std::size_t k = 0; k < n; ++k) {
    const double q = c * b.effective_radius_m[k], pr = b.overlap_m[k] * b.effective_radius_m[k];
    const double warm = b.sqrt_contact_radius[k];
    const double s = warm - jkr_halley_step(q, pr, warm);
    const double last = jkr_halley_step(q, pr, s);
    b.root[k] = s - last;
    const bool usable = jkr_warm_start_usable(q, warm);
    b.unsettled[k] = !usable ? 2 : (std::abs(last) <= kJkrHalleyTolerance * b.root[k] ? 0 : 1);
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (b.unsettled[k] == 0) [[likely]]
      continue;
    const double q = c * b.effective_radius_m[k], pr = b.overlap_m[k] * b.effective_radius_m[k];
    b.root[k] = b.unsettled[k] == 1 ? jkr_halley_refine(q, pr, b.root[k], kJkrMaxRefineSteps - 1)
                                    : jkr_sqrt_contact_radius(q, pr, b.sqrt_contact_radius[k]);
  }
}

/// The normal force of pair k (in reach: its JKR root solved).
template <NormalModel Normal>
[[gnu::always_inline]] inline NormalResult batch_normal(const PairLaw& law, const ContactBatch& b, std::size_t k) {
  if constexpr (Normal == NormalModel::hertz) {
    return hertz_normal(law.hertz, {b.overlap_m[k], b.effective_radius_m[k]});
  } else {
    return jkr_normal_at_root(law.jkr, b.root[k], b.jkr_repulsion_factor[k]);
  }
}

/// The contact pipeline (contact_law.hpp) over every pair of the batch, all of one material
/// pair `law` and all in reach (normal_in_reach), one vectorised loop. A wall contact enters as a
/// pair whose j is the wall (World::wall_responses): d its normal with |d| = 1, R* = r_i.
template <NormalModel Normal, RollingModel Rolling>
[[gnu::always_inline]] inline void resolve_batch(const PairLaw& law, double dt_s, ContactBatch& b) {
  if constexpr (Normal == NormalModel::jkr) solve_jkr_roots(law.jkr, b);
  const std::size_t n = b.size;
  SOILCAL_SIMD
  for (std::size_t k = 0; k < n; ++k) {
    ContactInput in;
    in.normal = b.d.get(k) * (1.0 / b.distance_m[k]);
    in.overlap_m = b.overlap_m[k];
    in.effective_radius_m = b.effective_radius_m[k];
    in.effective_mass_kg = b.effective_mass_kg[k];
    in.velocity_m_s = b.dv.get(k) + cross(b.lever.get(k), in.normal);
    in.omega_rel_rad_s = b.omega_rel.get(k);
    in.radius_i_m = b.radius_i_m[k];
    in.radius_j_m = b.radius_j_m[k];
    in.rolling_inertia_kg_m2 = b.rolling_inertia_kg_m2[k];
    in.dt_s = dt_s;
    ContactHistory h;
    h.shear_m = b.shear.get(k);
    h.roll_torque_Nm = b.roll.get(k);
    NormalResult nr = batch_normal<Normal>(law, b, k);
    ContactOutput out = contact_forces<Rolling>(law, in, nr, h);
    const double li = b.lever_i_m[k], lj = b.lever_j_m[k];
    const Vec3 nxf = cross(in.normal, out.tangential_N);
    b.force.set(k, out.force_N);
    b.torque_i.set(k, li * nxf + out.rolling_torque_Nm);
    b.torque_j.set(k, lj * nxf - out.rolling_torque_Nm);
    b.shear.set(k, h.shear_m);
    b.roll.set(k, h.roll_torque_Nm);
    b.sqrt_contact_radius[k] = nr.sqrt_contact_radius;
    b.rolling_i_Nm[k] = out.rolling_magnitude_i_Nm;
    b.rolling_j_Nm[k] = out.rolling_magnitude_j_Nm;
  }
}

}  // namespace soilcal::core
