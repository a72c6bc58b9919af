// World neighbour lists: the Verlet rebuild (cell sort, half pair list, wall candidates) and the
// partition of the pair rows into thread chunks.
#include "core/world.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/world_detail.hpp"

namespace soilcal::core {

using detail::fail;
using detail::kInf;

namespace {
std::atomic<PairLoop> pair_loop{PairLoop::automatic};

// The automatic choice of PairLoop: scan when the data the pair loop reads and writes per
// particle (position, velocity, spin, force, torque, radius, material, rolling sum) exceed the
// core's L2 cache (1 MiB if the system does not say). Measured on a Zen 5 with 1 MiB
// (docs/PERFORMANCE.md): the scan is 2-5 % slower up to ~5,000 spheres, 16-28 % faster from
// ~10,000 in random packings.
bool scans_pair_list(PairLoop choice, std::size_t particles) {
  if (choice != PairLoop::automatic) return choice == PairLoop::scan;
  constexpr std::size_t kBytesPerParticle = 5 * sizeof(Vec3) + 2 * sizeof(double) + sizeof(std::uint32_t);
  static const std::size_t l2_bytes = [] {
    const long b = sysconf(_SC_LEVEL2_CACHE_SIZE);
    return b > 0 ? static_cast<std::size_t>(b) : std::size_t{1} << 20;
  }();
  return particles * kBytesPerParticle > l2_bytes;
}
}  // namespace

void select_pair_loop(PairLoop loop) { pair_loop.store(loop, std::memory_order_relaxed); }
PairLoop selected_pair_loop() { return pair_loop.load(std::memory_order_relaxed); }
PairLoop pair_loop_from_name(std::string_view name) {
  if (name == "automatic") return PairLoop::automatic;
  if (name == "fused") return PairLoop::fused;
  if (name == "scan") return PairLoop::scan;
  throw std::invalid_argument("pair loop '" + std::string(name) + "' is not one of: automatic, fused, scan");
}

void World::rebuild_neighbors() {
  const std::size_t n = p_.size();
  // 1. keep the pair list as it is (its histories are looked up by the new one), save the wall
  // and mesh histories under stable keys
  std::swap(pairs_, previous_pairs_);
  previous_slot_ = slot_;
  std::vector<SavedHistory> saved_wall(walls_.size());
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    for (std::size_t k = 0; k < walls_[w].candidates.size(); ++k)
      if (walls_[w].history[k].active || walls_[w].history[k].touched)
        saved_wall[w].save_key(p_.id[walls_[w].candidates[k]], walls_[w].history[k]);
    saved_wall[w].finish();
  }
  const std::vector<SavedHistory> saved_mesh = save_mesh_histories();  // core/world_mesh.cpp

  // 2. sort particles by cell
  double r_max = 0.0, reach_max = 0.0;
  for (std::size_t i = 0; i < n; ++i) r_max = std::max(r_max, p_.radius_m[i]);
  for (double r : reach_) reach_max = std::max(reach_max, r);
  const std::vector<std::uint32_t> order = sort_into_cells(p_.position_m, 2.0 * r_max + reach_max, grid_);
  p_.permute(order);
  for (std::size_t k = 0; k < n; ++k) slot_[p_.id[k]] = static_cast<std::uint32_t>(k);

  // 3. the half pair list, 4. the wall candidates, then the thread chunks
  build_pair_list(r_max + reach_max);
  find_wall_candidates(saved_wall, r_max);
  find_mesh_candidates(saved_mesh, r_max);
  partition_rows();
  scan_pair_list_ = scans_pair_list(selected_pair_loop(), n);
  travel_since_build_m_ = 0.0;
  wall_travel_since_build_m_ = 0.0;
  rebuild_requested_ = false;
  ++rebuilds_;
}

namespace {
void clear_list(PairList& l) {
  l.first.clear();
  l.other.clear();
  l.row.clear();
  l.history.clear();
  l.active.clear();
  l.constants.clear();
  l.reach2_m2.clear();
}
}  // namespace

// Where the pair of stable ids (id_view, id_other) was in the previous list, if it was listed
// then. The previous list is a half list too, so the pair sits in the row of whichever of the
// two came first then (a scan of a few entries); `reversed` when that was id_other.
World::PreviousEntry World::previous_entry(std::uint32_t id_view, std::uint32_t id_other) const {
  const PairList& old = previous_pairs_;
  if (id_view >= previous_slot_.size() || id_other >= previous_slot_.size()) return {};  // added since
  const std::uint32_t a = previous_slot_[id_view], b = previous_slot_[id_other];
  const std::uint32_t row = std::min(a, b), col = std::max(a, b);
  if (row + 1 >= old.first.size()) return {};
  for (std::uint32_t e = old.first[row]; e < old.first[row + 1]; ++e)
    if (old.other[e] == col) return {e, row != a};
  return {};
}

// Appends pair (i, j), j > i, to `out`: its history, constants and touch distance carried over
// from the previous list when it was listed there (the constants depend only on the two spheres,
// and R*, m*, I_r and r_i + r_j are symmetric, so the copies are the same bits), else fresh.
void World::list_pair(std::uint32_t i, std::uint32_t j, bool jkr, PairList& out) const {
  out.other.push_back(j);
  out.row.push_back(i);
  const PreviousEntry old = previous_entry(p_.id[i], p_.id[j]);
  if (old.e != PreviousEntry::kNone) {
    const PairList& l = previous_pairs_;
    const bool in_use = l.active[old.e] != 0;
    out.history.push_back(!in_use ? ContactHistory{} : old.reversed ? l.history[old.e].reversed() : l.history[old.e]);
    out.active.push_back(in_use && (out.history.back().active || out.history.back().touched) ? 1 : 0);
    out.constants.push_back(l.constants[old.e]);
    out.reach2_m2.push_back(l.reach2_m2[old.e]);
    return;
  }
  const std::size_t nm = materials_.size();
  out.history.emplace_back();
  out.active.push_back(0);
  out.constants.push_back(pair_constants(i, j, jkr));
  const double touch = p_.radius_m[i] + p_.radius_m[j] + laws_[p_.material[i] * nm + p_.material[j]].max_gap_m;
  out.reach2_m2.push_back(touch * touch);
}

// Appends rows [begin, end) of the half list over the 27-cell stencil (j > i) to `out`, each pair
// with its own reach; histories of the pairs still in reach come from the previous list.
// out.first gets each row's start within `out`. `partner_reach_m` bounds r_j + reach over all
// partners: one distance test against r_i + that rejects most slots of the stencil before their
// radius, material and clump are read (the exact test decides the rest, so the list is the same).
// The cells wholly beyond that bound are not walked (later_runs_near), and the bound test is
// branch-free (near_slots): on a packing it passes one slot in six or so, at random, and its
// mispredicted branch, with the loop ends of the short runs, was most of the rebuild
// (docs/PERFORMANCE.md).
void World::list_rows(std::uint32_t begin, std::uint32_t end, double partner_reach_m, PairList& out) const {
  const std::size_t nm = materials_.size();
  const bool jkr = settings_.models.normal == NormalModel::jkr;
  thread_local NearSlots near;
  for (std::uint32_t i = begin; i < end; ++i) {
    out.first.push_back(static_cast<std::uint32_t>(out.other.size()));
    const double ri = p_.radius_m[i];
    near_slots(i, ri + partner_reach_m, near);
    const double* const reach_i = reach_.data() + p_.material[i] * nm;
    const std::uint32_t body_i = p_.body[i];
    for (std::size_t k = 0; k < near.size; ++k) {
      const std::uint32_t j = near.slot[k];
      const double reach = ri + p_.radius_m[j] + reach_i[p_.material[j]];
      if (!(near.distance2_m2[k] < reach * reach)) continue;
      if (body_i != Particles::kNoBody && body_i == p_.body[j]) continue;  // same clump
      list_pair(i, j, jkr, out);
    }
  }
}

// The later slots j of i's stencil with |x_j - x_i|^2 < bound^2, in the walk's order, with that
// |d|^2 (the expression the test had in the loop before, so the same pairs pass). The runs' slots
// are first listed in one array, 8 at a time (a run is mostly shorter), so that the test walks
// them in one loop, not one per run whose lengths are as random as the test; every slot is
// written and the count advanced by the test: no branch on either.
void World::near_slots(std::uint32_t i, double bound_m, NearSlots& near) const {
  constexpr std::uint32_t kStep = 8;
  const Vec3* const pos = p_.position_m.data();
  const Vec3 xi = pos[i];
  const double bound2 = bound_m * bound_m;
  StencilRuns runs;
  later_runs_near(grid_, i, xi, bound_m, runs);
  if (near.slot.size() < runs.slots + kStep) {
    near.slot.resize(2 * (runs.slots + kStep));
    near.candidate.resize(near.slot.size());
    near.distance2_m2.resize(near.slot.size());
  }
  std::uint32_t* const candidate = near.candidate.data();
  std::uint32_t t = 0;
  for (int r = 0; r < runs.count; ++r) {
    const std::uint32_t b = runs.begin[r], length = runs.end[r] - b;
    for (std::uint32_t o = 0; o < length; o += kStep)
      for (std::uint32_t q = 0; q < kStep; ++q) candidate[t + o + q] = b + o + q;
    t += length;
  }
  std::uint32_t* const slot = near.slot.data();
  double* const distance2 = near.distance2_m2.data();
  std::size_t n = 0;
  for (std::uint32_t k = 0; k < t; ++k) {
    const std::uint32_t j = candidate[k];
    const double d2 = norm_squared(pos[j] - xi);
    slot[n] = j;
    distance2[n] = d2;
    n += d2 < bound2 ? 1 : 0;
  }
  near.size = n;
}

// The half list. With threads the rows are listed in blocks in parallel, each block into a list of
// its own, and then copied into place in parallel: the same list as on one thread.
void World::build_pair_list(double partner_reach_m) {
  const auto n = static_cast<std::uint32_t>(p_.size());
  if (settings_.threads == 1) {
    clear_list(pairs_);
    list_rows(0, n, partner_reach_m, pairs_);
    pairs_.first.push_back(static_cast<std::uint32_t>(pairs_.other.size()));
    return;
  }
  const std::size_t blocks = 4 * static_cast<std::size_t>(settings_.threads);
  const auto row = [&](std::size_t b) { return static_cast<std::uint32_t>(n * b / blocks); };
  list_blocks_.resize(blocks);
  team().run(blocks, [&](std::size_t b) {
    clear_list(list_blocks_[b]);
    list_rows(row(b), row(b + 1), partner_reach_m, list_blocks_[b]);
  });
  std::vector<std::size_t> offset(blocks + 1, 0);
  for (std::size_t b = 0; b < blocks; ++b) offset[b + 1] = offset[b] + list_blocks_[b].other.size();
  const std::size_t total = offset[blocks];
  // resize, not clear: only the growth is initialised (serially); the copies below overwrite
  pairs_.first.resize(n + 1);
  pairs_.other.resize(total);
  pairs_.row.resize(total);
  pairs_.history.resize(total);
  pairs_.active.resize(total);
  pairs_.constants.resize(total);
  pairs_.reach2_m2.resize(total);
  team().run(blocks, [&](std::size_t b) {
    const PairList& l = list_blocks_[b];
    const auto at = static_cast<std::ptrdiff_t>(offset[b]);
    for (std::size_t r = 0; r < l.first.size(); ++r)
      pairs_.first[row(b) + r] = static_cast<std::uint32_t>(offset[b]) + l.first[r];
    std::copy(l.other.begin(), l.other.end(), pairs_.other.begin() + at);
    std::copy(l.row.begin(), l.row.end(), pairs_.row.begin() + at);
    std::copy(l.history.begin(), l.history.end(), pairs_.history.begin() + at);
    std::copy(l.active.begin(), l.active.end(), pairs_.active.begin() + at);
    std::copy(l.constants.begin(), l.constants.end(), pairs_.constants.begin() + at);
    std::copy(l.reach2_m2.begin(), l.reach2_m2.end(), pairs_.reach2_m2.begin() + at);
  });
  pairs_.first[n] = static_cast<std::uint32_t>(total);
}

// Wall candidates: only the cells that overlap the wall's box grown by the farthest reach (cells
// in index order, so the candidates stay in slot order).
void World::find_wall_candidates(const std::vector<SavedHistory>& saved_wall, double r_max) {
  const std::size_t nm = materials_.size();
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    Wall& wall = walls_[w];
    wall.candidates.clear();
    wall.history.clear();
    double grow = 0.0;
    for (std::size_t a = 0; a < nm; ++a) grow = std::max(grow, reach_[a * nm + wall.material]);
    grow += r_max;
    std::visit(
        [&](const auto& shape) {
          const WallBounds b = bounds(shape);
          const CellRange cells =
              cells_overlapping(grid_, b.lo_m - Vec3{grow, grow, grow}, b.hi_m + Vec3{grow, grow, grow});
          for (int z = cells.lo[2]; z <= cells.hi[2]; ++z)
            for (int y = cells.lo[1]; y <= cells.hi[1]; ++y)
              for (int x = cells.lo[0]; x <= cells.hi[0]; ++x) {
                const int cell = grid_.cell_index(x, y, z);
                for (std::uint32_t i = grid_.cell_start[cell]; i < grid_.cell_start[cell + 1]; ++i) {
                  const WallPoint wp = closest_point(shape, p_.position_m[i]);
                  if (!wp.valid) continue;
                  if (wp.distance_m < p_.radius_m[i] + reach_[p_.material[i] * nm + wall.material]) {
                    wall.candidates.push_back(i);
                    wall.history.push_back(saved_wall[w].load_key(p_.id[i]));
                  }
                }
              }
        },
        wall.shape);
    wall.responses.resize(wall.candidates.size());
  }
}

PairConstants World::pair_constants(std::size_t i, std::size_t j, bool jkr) const {
  PairConstants c;
  const double ri = p_.radius_m[i], rj = p_.radius_m[j];
  c.effective_radius_m = ri * rj / (ri + rj);
  const double inv_m = p_.inv_mass[i] + p_.inv_mass[j];
  c.effective_mass_kg = inv_m > 0.0 ? 1.0 / inv_m : 0.0;
  const double ii = p_.inertia_kg_m2[i] + p_.mass_kg[i] * ri * ri;
  const double ij = p_.inertia_kg_m2[j] + p_.mass_kg[j] * rj * rj;
  c.rolling_inertia_kg_m2 = ii * ij / (ii + ij);
  if (jkr)
    c.jkr_repulsion_factor =
        jkr_repulsion_factor(laws_[p_.material[i] * materials_.size() + p_.material[j]].jkr, c.effective_radius_m);
  return c;
}

// Splits the pair rows into contiguous chunks of about equal work (rows plus list entries): one
// chunk on one thread, else about kChunksPerColour per thread and colour, handed out dynamically
// so that a thread whose core is shared with other work takes fewer of them. The rows are
// cell-sorted and the list is a half list (j > i), so a chunk's reactions reach past its end by
// about one layer of cells (to its halo_end); each chunk is made to cover the reach of the one
// before, so a chunk writes only on its own rows and the next chunk's, and the chunks of one
// colour (even, odd) never write the same particle: no atomics, no buffers (pair_forces).
void World::partition_rows() {
  constexpr std::size_t kChunksPerColour = 4;
  const auto n = static_cast<std::uint32_t>(p_.size());
  chunks_.clear();
  wall_pieces_.clear();
  if (settings_.threads == 1) {
    chunks_.push_back({0, n, n});
    return;
  }
  partition_walls();
  const std::size_t k_count = 2 * kChunksPerColour * static_cast<std::size_t>(settings_.threads);
  const double total = static_cast<double>(n + pairs_.other.size());
  std::uint32_t row = 0, reach = 0;  // reach: the previous chunk's halo_end
  while (row < n) {
    Chunk c;
    c.begin = row;
    const double target = total * static_cast<double>(chunks_.size() + 1) / static_cast<double>(k_count);
    do ++row;
    while (row < n && (row < reach || static_cast<double>(row + pairs_.first[row]) < target));
    c.end = c.halo_end = row;
    for (std::uint32_t e = pairs_.first[c.begin]; e < pairs_.first[c.end]; ++e)
      c.halo_end = std::max(c.halo_end, pairs_.other[e] + 1);
    reach = c.halo_end;
    chunks_.push_back(c);
  }
}

// The walls' candidates in pieces of at most kPiece (a long wall split, short ones, such as the
// facets of a cylinder, grouped), the wall tasks of the threaded pair loop: task t is pieces
// [wall_task_first_[t], wall_task_first_[t + 1]).
void World::partition_walls() {
  constexpr std::uint32_t kPiece = 512;
  wall_task_first_.assign(1, 0);
  std::uint32_t in_task = 0;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const auto n = static_cast<std::uint32_t>(walls_[w].candidates.size());
    walls_[w].responses.resize(n);
    for (std::uint32_t b = 0; b < n;) {
      const std::uint32_t e = std::min(n, b + kPiece - in_task);
      wall_pieces_.push_back({static_cast<std::uint32_t>(w), b, e});
      in_task += e - b;
      b = e;
      if (in_task == kPiece) {
        wall_task_first_.push_back(static_cast<std::uint32_t>(wall_pieces_.size()));
        in_task = 0;
      }
    }
  }
  if (in_task > 0) wall_task_first_.push_back(static_cast<std::uint32_t>(wall_pieces_.size()));
}

}  // namespace soilcal::core
