// World contact forces: the pair loop (threaded by row chunks), the wall loop, and the one
// switch to the scene's model combination; each batch of contacts goes to the contact kernel
// of that combination (core/contact/contact_kernels.hpp).
#include "core/world.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>

#include "core/contact/contact_kernels.hpp"
#include "core/world_detail.hpp"

namespace soilcal::core {

using detail::fail;
using detail::kInf;
namespace {

// Calls f.template operator()<N, R>() for the scene's model combination: the one switch that
// picks the pair loop's instantiation (and its kernel), once per loop.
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
// resolve_contacts, and the history to carry on.
template <RollingModel R>
[[gnu::always_inline]] inline void gather_pair(ContactBatch& b, std::uint32_t e, std::uint32_t i, std::uint32_t j,
                                               const Vec3& d, double r, double overlap, double ri, double rj,
                                               const PairConstants& pc, const Particles& p, const ContactHistory& h) {
  const std::size_t k = b.size++;
  // the contact point halfway across the overlap: lever arms r - overlap / 2
  const double li = ri - 0.5 * overlap, lj = rj - 0.5 * overlap;
  b.entry[k] = e;
  b.row[k] = i;
  b.other[k] = j;
  b.d.set(k, d);
  b.distance_m[k] = r;
  b.overlap_m[k] = overlap;
  b.radius_i_m[k] = ri;
  b.radius_j_m[k] = rj;
  b.lever_i_m[k] = li;
  b.lever_j_m[k] = lj;
  b.effective_radius_m[k] = pc.effective_radius_m;
  b.effective_mass_kg[k] = pc.effective_mass_kg;
  b.rolling_inertia_kg_m2[k] = pc.rolling_inertia_kg_m2;
  b.jkr_repulsion_factor[k] = pc.jkr_repulsion_factor;
  b.dv.set(k, p.velocity_m_s[i] - p.velocity_m_s[j]);
  b.lever.set(k, li * p.omega_rad_s[i] + lj * p.omega_rad_s[j]);
  if constexpr (R == RollingModel::epsd) b.omega_rel.set(k, p.omega_rad_s[i] - p.omega_rad_s[j]);
  b.shear.set(k, h.shear_m);
  b.roll.set(k, h.roll_torque_Nm);
  b.sqrt_contact_radius[k] = h.sqrt_contact_radius;
}

// Appends candidate k (particle i) of a wall to the batch as a pair whose j is the wall: the
// normal as d with |d| = 1 (so n = d / |d| exactly), R* = r_i (Liu et al. 2023, Eq. 7 with
// R_wall = infinity), m* = m_i, the lever arm from the centre to the wall surface.
template <RollingModel R>
[[gnu::always_inline]] inline void gather_wall_contact(ContactBatch& b, std::uint32_t k, std::uint32_t i,
                                                       const WallPoint& wp, double ri, const PairLaw& law,
                                                       const Vec3& wall_velocity_m_s, const Particles& p,
                                                       const ContactHistory& h) {
  const std::size_t s = b.size++;
  b.entry[s] = k;
  b.row[s] = b.other[s] = i;
  b.d.set(s, wp.normal);
  b.distance_m[s] = 1.0;
  b.overlap_m[s] = ri - wp.distance_m;
  b.radius_i_m[s] = ri;
  b.radius_j_m[s] = 0.0;
  b.lever_i_m[s] = wp.distance_m;
  b.lever_j_m[s] = 0.0;
  b.effective_radius_m[s] = ri;
  b.effective_mass_kg[s] = p.inv_mass[i] > 0.0 ? p.mass_kg[i] : 0.0;
  b.rolling_inertia_kg_m2[s] = p.inertia_kg_m2[i] + p.mass_kg[i] * ri * ri;
  b.jkr_repulsion_factor[s] = jkr_repulsion_factor(law.jkr, ri);
  b.dv.set(s, p.velocity_m_s[i] - wall_velocity_m_s);
  b.lever.set(s, wp.distance_m * p.omega_rad_s[i]);
  if constexpr (R == RollingModel::epsd) b.omega_rel.set(s, p.omega_rad_s[i]);
  b.shear.set(s, h.shear_m);
  b.roll.set(s, h.roll_torque_Nm);
  b.sqrt_contact_radius[s] = h.sqrt_contact_radius;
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

// Threads: the chunks in two colours, even chunks first, then odd ones with the walls in pieces
// (partition_rows): a chunk writes its reactions only on its own rows and the next chunk's, so
// the chunks of one colour never write the same particle, and the wall pieces write only their
// candidates' responses, applied afterwards in wall order (apply_wall_responses). Each particle's
// forces are then summed in an order fixed by the partition, whichever thread ran which task:
// bitwise reproducible for a given thread count.
template <NormalModel N, RollingModel R>
void World::pair_forces() {
  if (settings_.threads == 1) {
    contacts_ += pair_rows<N, R>(chunks_[0]);
    return;
  }
  chunk_contacts_.assign(chunks_.size(), 0);
  const std::size_t even = (chunks_.size() + 1) / 2, odd = chunks_.size() / 2;
  team().run(even, [&](std::size_t k) { chunk_contacts_[2 * k] = pair_rows<N, R>(chunks_[2 * k]); });
  team().run(odd + wall_task_first_.size() - 1, [&](std::size_t k) {
    if (k < odd) {
      chunk_contacts_[2 * k + 1] = pair_rows<N, R>(chunks_[2 * k + 1]);
      return;
    }
    for (std::uint32_t p = wall_task_first_[k - odd]; p < wall_task_first_[k - odd + 1]; ++p)
      wall_piece<N, R>(wall_pieces_[p]);
  });
  for (std::size_t c : chunk_contacts_) contacts_ += c;
}

// The pair loop: the listed pairs in reach of one material pair are gathered into a batch
// (contact_batch.hpp), resolved in one vectorised loop, and their forces, torques and histories
// scattered; a listed pair out of reach has its history reset. Two ways to find the pairs in
// reach, the same pairs in the same order, so the same bits (PairLoop): row by row with a branch
// per neighbour (`fused`), or a flat scan into a compacted buffer first (`scan`, reach_scan.hpp),
// which pays where the particles' data outgrow the cache and the mispredicted branches stall on
// its misses (docs/PERFORMANCE.md).
template <NormalModel N, RollingModel R>
std::size_t World::pair_rows(const Chunk& chunk) {
  const std::size_t nm = materials_.size();
  const double* const rad = p_.radius_m.data();
  const std::uint32_t* const mat = p_.material.data();
  ContactHistory* const history = pairs_.history.data();
  std::uint8_t* const active = pairs_.active.data();
  const PairConstants* const constants = pairs_.constants.data();
  thread_local ContactBatch batch;
  batch.size = 0;
  const PairLaw* batch_law = nullptr;
  std::size_t contacts = 0;
  const auto break_contact = [&](std::uint32_t e) __attribute__((always_inline)) {
    if (!active[e]) return;
    history[e] = ContactHistory{};
    active[e] = 0;
  };
  // entry e = (i, j) with |d| under its reach: into the batch if the normal law acts there
  const auto take = [&](std::uint32_t e, std::uint32_t i, std::uint32_t j, const Vec3& d, double r)
      __attribute__((always_inline)) {
    const double ri = rad[i], rj = rad[j];
    const double overlap = ri + rj - r;
    const PairLaw& law = laws_[mat[i] * nm + mat[j]];
    ContactHistory& h = history[e];
    if (!normal_in_reach<N>(law, {overlap, constants[e].effective_radius_m}, h)) [[unlikely]]
      return break_contact(e);
    if (&law != batch_law || batch.size == ContactBatch::kCapacity) {
      if (batch.size > 0) contacts += resolve_and_scatter<N, R>(*batch_law, batch);
      batch_law = &law;
    }
    gather_pair<R>(batch, e, i, j, d, r, overlap, ri, rj, constants[e], p_, h);
  };
  if (scan_pair_list_) {
    const ReachScanInput in{p_.position_m.data(),    p_.size(), pairs_.row.data(), pairs_.other.data(),
                            pairs_.reach2_m2.data(), active};
    thread_local InReach found;
    for (std::uint32_t e = pairs_.first[chunk.begin], end = pairs_.first[chunk.end]; e < end;) {
      e = scan_reach(in, e, end, found);
      for (std::size_t k = 0; k < found.broken_size; ++k) break_contact(found.broken[k]);
      for (std::size_t k = 0; k < found.size; ++k)
        take(found.entry[k], found.row[k], found.other[k], {found.dx_m[k], found.dy_m[k], found.dz_m[k]},
             found.distance_m[k]);
    }
  } else {
    const Vec3* const pos = p_.position_m.data();
    const std::uint32_t* const first = pairs_.first.data();
    const std::uint32_t* const other = pairs_.other.data();
    const double* const reach2 = pairs_.reach2_m2.data();
    for (std::uint32_t i = chunk.begin; i < chunk.end; ++i) {
      const Vec3 xi = pos[i];
      for (std::uint32_t e = first[i]; e < first[i + 1]; ++e) {
        const std::uint32_t j = other[e];
        const Vec3 d = pos[j] - xi;
        const double d2 = reach_distance2(d);
        if (d2 < reach2[e]) take(e, i, j, d, std::sqrt(d2));
        else break_contact(e);
      }
    }
  }
  if (batch.size > 0) contacts += resolve_and_scatter<N, R>(*batch_law, batch);
  return contacts;
}

// Resolves the batch and scatters its results: forces and torques on i and j, the histories.
// Returns the contacts.
template <NormalModel N, RollingModel R>
std::size_t World::resolve_and_scatter(const PairLaw& law, ContactBatch& b) {
  resolve_contacts<N, R>(law, dt_, b);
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
    force[j] -= f;
    torque[j] += b.torque_j.get(k);
    if constexpr (R == RollingModel::constant_torque) roll[j] += b.rolling_j_Nm[k];
  }
  const std::size_t n = b.size;
  b.size = 0;
  return n;
}

// Candidates [begin, end) of a wall through the batched pipeline: each in reach is gathered with
// the wall as body j (gather_wall_contact), resolved a batch at a time, and its response stored
// unapplied (apply_wall_responses applies them in candidate order, with threads or without).
template <NormalModel N, RollingModel R, class Shape>
void World::wall_responses(Wall& wall, const Shape& shape, std::size_t begin, std::size_t end) {
  thread_local ContactBatch batch;
  batch.size = 0;
  const PairLaw* batch_law = nullptr;
  for (std::size_t k = begin; k < end; ++k) {
    wall.responses[k].in_contact = false;
    const std::uint32_t i = wall.candidates[k];
    const double ri = p_.radius_m[i];
    const PairLaw& law = laws_[p_.material[i] * materials_.size() + wall.material];
    ContactHistory& h = wall.history[k];
    const WallPoint wp = closest_point(shape, p_.position_m[i]);
    if (!wp.valid || wp.distance_m >= ri + law.max_gap_m || !normal_in_reach<N>(law, {ri - wp.distance_m, ri}, h)) {
      if (h.active) h = ContactHistory{};
      continue;
    }
    if (&law != batch_law || batch.size == ContactBatch::kCapacity) {
      if (batch.size > 0) store_wall_batch<N, R>(wall, *batch_law, batch);
      batch_law = &law;
    }
    gather_wall_contact<R>(batch, static_cast<std::uint32_t>(k), i, wp, ri, law, wall.velocity_m_s, p_, h);
  }
  if (batch.size > 0) store_wall_batch<N, R>(wall, *batch_law, batch);
}

// Resolves a batch of one wall's contacts and stores their responses and histories.
template <NormalModel N, RollingModel R>
void World::store_wall_batch(Wall& wall, const PairLaw& law, ContactBatch& b) {
  resolve_contacts<N, R>(law, dt_, b);
  for (std::size_t s = 0; s < b.size; ++s) {
    ContactHistory& h = wall.history[b.entry[s]];
    h.shear_m = b.shear.get(s);
    h.roll_torque_Nm = b.roll.get(s);
    h.sqrt_contact_radius = b.sqrt_contact_radius[s];
    h.touched = N == NormalModel::jkr;
    h.active = true;
    WallResponse& c = wall.responses[b.entry[s]];
    c.in_contact = true;
    c.normal = b.d.get(s);
    c.lever_m = b.lever_i_m[s];
    c.overlap_m = b.overlap_m[s];
    c.force_N = b.force.get(s);
    c.torque_Nm = b.torque_i.get(s);
    c.rolling_magnitude_Nm = b.rolling_i_Nm[s];
  }
  b.size = 0;
}

// Adds a contact to particle i and, as the reaction, to the wall (torque about `ref`).
template <RollingModel R>
void World::apply_wall_response(Wall& wall, std::uint32_t i, const WallResponse& c, const Vec3& ref) {
  ++wall_contacts_;
  if (c.overlap_m > settings_.max_overlap_fraction * p_.radius_m[i]) [[unlikely]]
    record(SimulationError::Kind::overlap, i, c.overlap_m);
  p_.force_N[i] += c.force_N;
  p_.torque_Nm[i] += c.torque_Nm;
  if constexpr (R == RollingModel::constant_torque) p_.rolling_magnitude_Nm[i] += c.rolling_magnitude_Nm;
  const Vec3 contact_point = p_.position_m[i] + c.lever_m * c.normal;
  wall.force_N -= c.force_N;
  wall.torque_Nm -= cross(contact_point - ref, c.force_N);
}

// The walls' contacts: on one thread here, wall by wall; with threads in pieces (wall_piece, in
// parallel with the pair chunks). Either way they are applied afterwards in candidate order.
template <NormalModel N, RollingModel R>
void World::wall_forces() {
  if (settings_.threads == 1)
    for (Wall& wall : walls_)
      std::visit([&](const auto& shape) { wall_responses<N, R>(wall, shape, 0, wall.candidates.size()); }, wall.shape);
  apply_wall_responses<R>();
}

template <NormalModel N, RollingModel R>
void World::wall_piece(const WallPiece& piece) {
  Wall& wall = walls_[piece.wall];
  std::visit([&](const auto& shape) { wall_responses<N, R>(wall, shape, piece.begin, piece.end); }, wall.shape);
}

template <RollingModel R>
void World::apply_wall_responses() {
  for (Wall& wall : walls_) {
    wall.force_N = {};
    wall.torque_Nm = {};
    const Vec3 ref = reference_point(wall.shape);
    for (std::size_t k = 0; k < wall.candidates.size(); ++k)
      if (wall.responses[k].in_contact) apply_wall_response<R>(wall, wall.candidates[k], wall.responses[k], ref);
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
