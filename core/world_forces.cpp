// World contact forces: the pair loop (threaded by row chunks), the wall loop, and the one
// switch to the inlined contact pipeline of the scene's models.
#include "core/world.hpp"

#include <algorithm>
#include <cmath>

#include "core/world_detail.hpp"

namespace soilcal::core {

using detail::fail;
using detail::kInf;
namespace {

// Calls f.template operator()<N, R>() for the scene's model combination: the one switch that
// picks the inlined contact pipeline, once per loop.
template <class F>
void dispatch(const ContactModels& m, F&& f) {
  auto with_rolling = [&]<NormalModel N>() {
    switch (m.rolling) {
      case RollingModel::none: f.template operator()<N, RollingModel::none>(); break;
      case RollingModel::constant_torque: f.template operator()<N, RollingModel::constant_torque>(); break;
      case RollingModel::epsd: f.template operator()<N, RollingModel::epsd>(); break;
    }
  };
  if (m.normal == NormalModel::hertz) with_rolling.template operator()<NormalModel::hertz>();
  else with_rolling.template operator()<NormalModel::jkr>();
}

// The contact input of a pair at centre distance r along d (i to j): normal, overlap, the
// pair's constants, and the relative velocity of the contact point, halfway across the overlap.
template <RollingModel R>
[[gnu::always_inline]] inline ContactInput pair_input(const Vec3& d, double r, double ri, double rj,
                                                      const PairConstants& pc, const Vec3& v_i, const Vec3& v_j,
                                                      const Vec3& w_i, const Vec3& w_j, double dt_s) {
  ContactInput in;
  in.normal = d * (1.0 / r);
  in.overlap_m = ri + rj - r;
  in.effective_radius_m = pc.effective_radius_m;
  in.effective_mass_kg = pc.effective_mass_kg;
  in.jkr_repulsion_factor = pc.jkr_repulsion_factor;
  const double li = ri - 0.5 * in.overlap_m, lj = rj - 0.5 * in.overlap_m;  // lever arms
  in.velocity_m_s = v_i - v_j + cross(li * w_i + lj * w_j, in.normal);
  if constexpr (R == RollingModel::epsd) {
    in.omega_rel_rad_s = w_i - w_j;
    in.rolling_inertia_kg_m2 = pc.rolling_inertia_kg_m2;
  }
  in.radius_i_m = ri;
  in.radius_j_m = rj;
  in.dt_s = dt_s;
  return in;
}

}  // namespace

// Rare path. With threads the smallest slot wins, so the report does not depend on timing.
void World::record(SimulationError::Kind kind, std::uint32_t slot, double value) {
  SOILCAL_OMP(omp critical(soilcal_record)) {
    if (!failure_.set || slot < failure_.slot) failure_ = {true, kind, slot, value};
  }
}

template <NormalModel N, RollingModel R>
void World::pair_forces() {
  const int t_count = settings_.threads;
  std::size_t contacts_total = 0;
  if (t_count == 1) {
    contacts_total = pair_rows<N, R, false>(chunks_[0], scratch_[0]);
  } else {
    const auto k_count = static_cast<std::ptrdiff_t>(chunks_.size());
    SOILCAL_OMP(omp parallel for num_threads(t_count) schedule(dynamic, 1) reduction(+ : contacts_total))
    for (std::ptrdiff_t k = 0; k < k_count; ++k) contacts_total += pair_rows<N, R, true>(chunks_[k], scratch_[k]);
  }
  // halo reactions, in chunk order
  for (std::size_t t = 0; t < chunks_.size(); ++t) {
    const Chunk& c = chunks_[t];
    Scratch& h = scratch_[t];
    for (std::uint32_t j = c.end; j < c.halo_end; ++j) {
      p_.force_N[j] += h.force_N[j - c.end];
      p_.torque_Nm[j] += h.torque_Nm[j - c.end];
      p_.rolling_magnitude_Nm[j] += h.rolling_Nm[j - c.end];
    }
  }
  contacts_ += contacts_total;
}

template <NormalModel N, RollingModel R, bool Threaded>
std::size_t World::pair_rows(const Chunk& chunk, Scratch& halo) {
  const std::size_t nm = materials_.size();
  const double dt = dt_;
  const double overlap_bound = settings_.max_overlap_fraction;
  std::size_t contacts = 0;
  Vec3* const force = p_.force_N.data();
  Vec3* const torque = p_.torque_Nm.data();
  double* const roll = p_.rolling_magnitude_Nm.data();
  const Vec3* const pos = p_.position_m.data();
  const Vec3* const vel = p_.velocity_m_s.data();
  const Vec3* const omega = p_.omega_rad_s.data();
  const double* const rad = p_.radius_m.data();
  const std::uint32_t* const mat = p_.material.data();
  const PairLaw* const laws = laws_.data();
  const std::uint32_t* const first = pairs_.first.data();
  const std::uint32_t* const other = pairs_.other.data();
  ContactHistory* const history = pairs_.history.data();
  std::uint8_t* const active = pairs_.active.data();
  const PairConstants* const constants = pairs_.constants.data();
  const std::uint32_t end = chunk.end;
  Vec3* const halo_force = halo.force_N.data();
  Vec3* const halo_torque = halo.torque_Nm.data();
  double* const halo_roll = halo.rolling_Nm.data();
  if constexpr (Threaded) halo.zero();
  for (std::size_t i = chunk.begin; i < end; ++i) {
    const Vec3 xi = pos[i];
    const double ri = rad[i];
    const PairLaw* const row_laws = laws + mat[i] * nm;
    Vec3 fi{}, ti{};
    double roll_i = 0.0;
    for (std::uint32_t e = first[i]; e < first[i + 1]; ++e) {
      const std::uint32_t j = other[e];
      const Vec3 d = pos[j] - xi;
      const double rsq = norm_squared(d);
      const PairLaw& law = row_laws[mat[j]];
      const double rj = rad[j];
      const double touch = ri + rj + law.max_gap_m;
      if (rsq >= touch * touch) {  // reject non-touching neighbours before anything else
        if (active[e]) {
          history[e] = ContactHistory{};
          active[e] = 0;
        }
        continue;
      }
      ContactHistory& h = history[e];
      const double r = std::sqrt(rsq);
      const ContactInput in = pair_input<R>(d, r, ri, rj, constants[e], vel[i], vel[j], omega[i], omega[j], dt);
      const double li = ri - 0.5 * in.overlap_m, lj = rj - 0.5 * in.overlap_m;  // lever arms
      const ContactOutput out = resolve_contact<N, R>(law, in, h);
      active[e] = h.active || h.touched ? 1 : 0;
      if (!out.in_contact) continue;
      ++contacts;
      if (in.overlap_m > overlap_bound * std::min(ri, rj)) [[unlikely]]
        record(SimulationError::Kind::overlap, static_cast<std::uint32_t>(i), in.overlap_m);
      fi += out.force_N;
      const Vec3 nxf = cross(in.normal, out.tangential_N);
      ti += li * nxf;
      Vec3 tj = lj * nxf;
      if constexpr (R == RollingModel::epsd) {
        ti += out.rolling_torque_Nm;
        tj -= out.rolling_torque_Nm;
      }
      // reaction on j: own chunk directly, past its end (threads only) into the halo buffer
      if constexpr (R == RollingModel::constant_torque) roll_i += out.rolling_magnitude_i_Nm;
      if (!Threaded || j < end) {
        force[j] -= out.force_N;
        torque[j] += tj;
        if constexpr (R == RollingModel::constant_torque) roll[j] += out.rolling_magnitude_j_Nm;
      } else {
        halo_force[j - end] -= out.force_N;
        halo_torque[j - end] += tj;
        if constexpr (R == RollingModel::constant_torque) halo_roll[j - end] += out.rolling_magnitude_j_Nm;
      }
    }
    force[i] += fi;
    torque[i] += ti;
    roll[i] += roll_i;
  }
  return contacts;
}

template <NormalModel N, RollingModel R>
void World::wall_forces() {
  const std::size_t nm = materials_.size();
  for (Wall& wall : walls_) {
    wall.force_N = {};
    wall.torque_Nm = {};
    const Vec3 ref = reference_point(wall.shape);
    std::size_t contacts = 0;
    std::visit(
        [&](const auto& shape) {
          for (std::size_t k = 0; k < wall.candidates.size(); ++k) {
            const std::uint32_t i = wall.candidates[k];
            const double ri = p_.radius_m[i];
            const PairLaw& law = laws_[p_.material[i] * nm + wall.material];
            ContactHistory& h = wall.history[k];
            const WallPoint wp = closest_point(shape, p_.position_m[i]);
            if (!wp.valid || wp.distance_m >= ri + law.max_gap_m) {
              if (h.active) h = ContactHistory{};
              continue;
            }
            ContactInput in;
            in.normal = wp.normal;
            in.overlap_m = ri - wp.distance_m;
            in.effective_radius_m = ri;  // Liu et al. 2023, Eq. 7 with R_wall = infinity
            in.effective_mass_kg = p_.inv_mass[i] > 0.0 ? p_.mass_kg[i] : 0.0;
            const double li = wp.distance_m;  // centre to the wall surface
            in.velocity_m_s = p_.velocity_m_s[i] - wall.velocity_m_s + cross(li * p_.omega_rad_s[i], in.normal);
            if constexpr (R == RollingModel::epsd) {
              in.omega_rel_rad_s = p_.omega_rad_s[i];
              in.rolling_inertia_kg_m2 = p_.inertia_kg_m2[i] + p_.mass_kg[i] * ri * ri;
            }
            in.radius_i_m = ri;
            in.radius_j_m = 0.0;
            in.dt_s = dt_;
            const ContactOutput out = resolve_contact<N, R>(law, in, h);
            if (!out.in_contact) continue;
            ++contacts;
            if (in.overlap_m > settings_.max_overlap_fraction * ri) [[unlikely]]
              record(SimulationError::Kind::overlap, i, in.overlap_m);
            p_.force_N[i] += out.force_N;
            p_.torque_Nm[i] += li * cross(in.normal, out.tangential_N);
            if constexpr (R == RollingModel::constant_torque) {
              p_.rolling_magnitude_Nm[i] += out.rolling_magnitude_i_Nm;
            } else if constexpr (R == RollingModel::epsd) {
              p_.torque_Nm[i] += out.rolling_torque_Nm;
            }
            const Vec3 contact_point = p_.position_m[i] + li * in.normal;
            wall.force_N -= out.force_N;
            wall.torque_Nm -= cross(contact_point - ref, out.force_N);
          }
        },
        wall.shape);
    wall_contacts_ += contacts;
  }
}

void World::compute_forces() {
  contacts_ = 0;
  wall_contacts_ = 0;
  dispatch(settings_.models, [&]<NormalModel N, RollingModel R>() {
    pair_forces<N, R>();
    wall_forces<N, R>();
  });
  bond_forces();
}

}  // namespace soilcal::core
