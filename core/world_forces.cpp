// World contact forces: the pair loop (threaded by row chunks), the wall loop, and the one
// switch to the inlined contact pipeline of the scene's models.
#include "core/world.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>

#include "core/contact/contact_batch.hpp"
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

// Appends pair e = (i, j) at centre distance r along d (i to j) to the batch: the inputs of
// resolve_batch, and the history to carry on.
template <RollingModel R>
[[gnu::always_inline]] inline void gather_pair(ContactBatch& b, std::uint32_t e, std::uint32_t i, std::uint32_t j,
                                               const Vec3& d, double r, double overlap, double ri, double rj,
                                               const PairConstants& pc, const Particles& p, const ContactHistory& h) {
  const std::size_t k = b.size++;
  b.entry[k] = e;
  b.row[k] = i;
  b.other[k] = j;
  b.d.set(k, d);
  b.distance_m[k] = r;
  b.overlap_m[k] = overlap;
  b.radius_i_m[k] = ri;
  b.radius_j_m[k] = rj;
  b.effective_radius_m[k] = pc.effective_radius_m;
  b.effective_mass_kg[k] = pc.effective_mass_kg;
  b.rolling_inertia_kg_m2[k] = pc.rolling_inertia_kg_m2;
  b.jkr_repulsion_factor[k] = pc.jkr_repulsion_factor;
  // the contact point halfway across the overlap: lever arms r - overlap / 2
  const double li = ri - 0.5 * overlap, lj = rj - 0.5 * overlap;
  b.dv.set(k, p.velocity_m_s[i] - p.velocity_m_s[j]);
  b.lever.set(k, li * p.omega_rad_s[i] + lj * p.omega_rad_s[j]);
  if constexpr (R == RollingModel::epsd) b.omega_rel.set(k, p.omega_rad_s[i] - p.omega_rad_s[j]);
  b.shear.set(k, h.shear_m);
  b.roll.set(k, h.roll_torque_Nm);
  b.sqrt_contact_radius[k] = h.sqrt_contact_radius;
}

}  // namespace

// Rare path. With threads the smallest slot wins, so the report does not depend on timing.
void World::record(SimulationError::Kind kind, std::uint32_t slot, double value) {
  static std::mutex m;
  const std::lock_guard<std::mutex> lock(m);
  if (!failure_.set || slot < failure_.slot) failure_ = {true, kind, slot, value};
}

ThreadTeam& World::team() {
  if (!team_) team_ = std::make_unique<ThreadTeam>(settings_.threads);
  return *team_;
}

template <NormalModel N, RollingModel R>
void World::pair_forces() {
  std::size_t contacts_total = 0;
  if (settings_.threads == 1) {
    contacts_total = pair_rows<N, R, false>(chunks_[0], scratch_[0]);
  } else {
    chunk_contacts_.assign(chunks_.size(), 0);
    team().run(chunks_.size(),
               [&](std::size_t k) { chunk_contacts_[k] = pair_rows<N, R, true>(chunks_[k], scratch_[k]); });
    for (std::size_t c : chunk_contacts_) contacts_total += c;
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

// The pair loop in three passes over batches of pairs (contact_batch.hpp): gather the pairs in
// reach of one material pair (rejecting the rest first), resolve the batch in one vectorised
// loop, scatter its forces, torques and histories.
template <NormalModel N, RollingModel R, bool Threaded>
std::size_t World::pair_rows(const Chunk& chunk, Scratch& halo) {
  const std::size_t nm = materials_.size();
  const Vec3* const pos = p_.position_m.data();
  const double* const rad = p_.radius_m.data();
  const std::uint32_t* const mat = p_.material.data();
  const std::uint32_t* const first = pairs_.first.data();
  const std::uint32_t* const other = pairs_.other.data();
  ContactHistory* const history = pairs_.history.data();
  std::uint8_t* const active = pairs_.active.data();
  const PairConstants* const constants = pairs_.constants.data();
  const double* const reach2 = pairs_.reach2_m2.data();
  thread_local ContactBatch batch;
  batch.size = 0;
  const PairLaw* batch_law = nullptr;
  std::size_t contacts = 0;
  if constexpr (Threaded) halo.zero();
  for (std::uint32_t i = chunk.begin; i < chunk.end; ++i) {
    const Vec3 xi = pos[i];
    const double ri = rad[i];
    const PairLaw* const row_laws = laws_.data() + mat[i] * nm;
    for (std::uint32_t e = first[i]; e < first[i + 1]; ++e) {
      const std::uint32_t j = other[e];
      const Vec3 d = pos[j] - xi;
      const double rsq = norm_squared(d);
      ContactHistory& h = history[e];
      bool in_reach = rsq < reach2[e];  // reject non-touching neighbours before anything else
      double r = 0.0, overlap = 0.0, rj = 0.0;
      if (in_reach) {
        rj = rad[j];
        r = std::sqrt(rsq);
        overlap = ri + rj - r;
        in_reach = normal_in_reach<N>(row_laws[mat[j]], {overlap, constants[e].effective_radius_m}, h);
      }
      if (!in_reach) {
        if (active[e]) {
          h = ContactHistory{};
          active[e] = 0;
        }
        continue;
      }
      const PairLaw& law = row_laws[mat[j]];
      if (&law != batch_law || batch.size == ContactBatch::kCapacity) {
        if (batch.size > 0) contacts += resolve_and_scatter<N, R, Threaded>(*batch_law, chunk, halo, batch);
        batch_law = &law;
      }
      gather_pair<R>(batch, e, i, j, d, r, overlap, ri, rj, constants[e], p_, h);
    }
  }
  if (batch.size > 0) contacts += resolve_and_scatter<N, R, Threaded>(*batch_law, chunk, halo, batch);
  return contacts;
}

// Resolves the batch and scatters its results: forces and torques on i and j (j past the
// chunk's end into the halo buffer, threads only), the histories. Returns the contacts.
template <NormalModel N, RollingModel R, bool Threaded>
std::size_t World::resolve_and_scatter(const PairLaw& law, const Chunk& chunk, Scratch& halo, ContactBatch& b) {
  resolve_batch<N, R>(law, dt_, b);
  const double overlap_bound = settings_.max_overlap_fraction;
  Vec3* const force = p_.force_N.data();
  Vec3* const torque = p_.torque_Nm.data();
  double* const roll = p_.rolling_magnitude_Nm.data();
  for (std::size_t k = 0; k < b.size; ++k) {
    const std::uint32_t e = b.entry[k], i = b.row[k], j = b.other[k];
    ContactHistory& h = pairs_.history[e];
    h.shear_m = b.shear.get(k);
    h.roll_torque_Nm = b.roll.get(k);
    h.sqrt_contact_radius = b.sqrt_contact_radius[k];
    h.touched = N == NormalModel::jkr;
    h.active = true;
    pairs_.active[e] = 1;
    if (b.overlap_m[k] > overlap_bound * std::min(b.radius_i_m[k], b.radius_j_m[k])) [[unlikely]]
      record(SimulationError::Kind::overlap, i, b.overlap_m[k]);
    const Vec3 f = b.force.get(k);
    force[i] += f;
    torque[i] += b.torque_i.get(k);
    if constexpr (R == RollingModel::constant_torque) roll[i] += b.rolling_i_Nm[k];
    if (!Threaded || j < chunk.end) {
      force[j] -= f;
      torque[j] += b.torque_j.get(k);
      if constexpr (R == RollingModel::constant_torque) roll[j] += b.rolling_j_Nm[k];
    } else {
      halo.force_N[j - chunk.end] -= f;
      halo.torque_Nm[j - chunk.end] += b.torque_j.get(k);
      if constexpr (R == RollingModel::constant_torque) halo.rolling_Nm[j - chunk.end] += b.rolling_j_Nm[k];
    }
  }
  const std::size_t n = b.size;
  b.size = 0;
  return n;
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
    mesh_forces<N, R>();  // core/world_mesh.cpp
  });
  bond_forces();
}

}  // namespace soilcal::core
