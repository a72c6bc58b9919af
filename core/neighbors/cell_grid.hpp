#pragma once
/// Uniform cell grid over the particles' bounding box, filled by a counting sort. Used at each
/// neighbour rebuild both to re-sort the particles (cache locality) and to find candidate pairs.

#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"

namespace soilcal::core {

struct CellGrid {
  Vec3 origin_m{};
  double cell_size_m = 0.0;
  int nx = 0, ny = 0, nz = 0;
  std::vector<std::uint32_t> cell_start;  ///< slot range of cell c: [cell_start[c], cell_start[c+1])
  std::vector<std::uint32_t> cell_of;     ///< cell of each (sorted) slot

  [[nodiscard]] int cell_index(int ix, int iy, int iz) const { return (iz * ny + iy) * nx + ix; }
};

/// Inclusive cell index ranges (x, y, z); empty when lo > hi in some axis.
struct CellRange {
  int lo[3] = {0, 0, 0};
  int hi[3] = {-1, -1, -1};
};

/// The cells that can hold a particle with position in the box [lo_m, hi_m] (bounds may be
/// infinite). Uses the binning arithmetic of sort_into_cells, so no such particle is missed.
CellRange cells_overlapping(const CellGrid& grid, const Vec3& lo_m, const Vec3& hi_m);

/// Bins `positions` into cells of at least `min_cell_size_m` (grown if the box would need more
/// than ~2 cells per particle) and returns the slot order that sorts particles by cell. After
/// the caller applies the order, `grid.cell_start` / `grid.cell_of` describe the sorted slots.
std::vector<std::uint32_t> sort_into_cells(const std::vector<Vec3>& positions, double min_cell_size_m, CellGrid& grid);

/// The 27-cell stencil walk of a half neighbour list, in runs: calls visit_run(begin, end) for
/// the sorted slots m > k of the cell of slot k and the 26 around it, cells in index order (z,
/// then y, then x). Slots are sorted by cell, so the three cells x-1..x+1 of one (y, z) row are
/// one contiguous run of slots; rows whose cells all come before k's are skipped. Each pair of
/// slots in neighbouring cells is met once, from its lower slot.
template <class VisitRun>
void for_each_later_run_in_stencil(const CellGrid& grid, std::uint32_t k, VisitRun&& visit_run) {
  const std::uint32_t c = grid.cell_of[k];
  const int ix = static_cast<int>(c % grid.nx);
  const int iy = static_cast<int>((c / grid.nx) % grid.ny);
  const int iz = static_cast<int>(c / (static_cast<std::uint32_t>(grid.nx) * grid.ny));
  const int x_lo = std::max(ix - 1, 0), x_hi = std::min(ix + 1, grid.nx - 1);
  for (int z = iz; z <= std::min(iz + 1, grid.nz - 1); ++z)
    for (int y = (z == iz ? iy : std::max(iy - 1, 0)); y <= std::min(iy + 1, grid.ny - 1); ++y) {
      const std::uint32_t begin = std::max(grid.cell_start[grid.cell_index(x_lo, y, z)], k + 1);
      const std::uint32_t end = grid.cell_start[grid.cell_index(x_hi, y, z) + 1];
      if (begin < end) visit_run(begin, end);
    }
}

/// The runs of slots of a walk (later_runs_near): at most five rows of cells.
struct StencilRuns {
  int count = 0;
  std::uint32_t slots = 0;  ///< of all runs together
  std::uint32_t begin[5] = {}, end[5] = {};
};

/// The runs of for_each_later_run_in_stencil for slot k, in its order, without the cells whose box
/// lies wholly farther than `bound_m` from `x_m`, the position k was binned at: a row is dropped,
/// or cut to the cells of it that can hold a slot within bound_m, by the distance from x_m to the
/// cells' boxes. The boxes are widened by a margin far above the rounding of the binning (one part
/// in 1e6 of a cell), so every slot left out is farther than bound_m: a list built from the runs
/// is the same. On a packing about a quarter of the stencil's slots go (the corners and edges of
/// the 27 cells). Without a branch on the rows that go (as random as the position): the loops
/// over the rows branch only at the grid's edges.
inline void later_runs_near(const CellGrid& grid, std::uint32_t k, const Vec3& x_m, double bound_m, StencilRuns& runs) {
  const std::uint32_t c = grid.cell_of[k];
  const int ix = static_cast<int>(c % grid.nx);
  const int iy = static_cast<int>((c / grid.nx) % grid.ny);
  const int iz = static_cast<int>(c / (static_cast<std::uint32_t>(grid.nx) * grid.ny));
  const double h = grid.cell_size_m, margin = 1e-6 * h, bound2 = bound_m * bound_m;
  // the gaps from x_m to the faces of its cell (the boxes of the cells beyond them), squared
  const auto below = [&](double x, double origin, int i) {
    const double g = std::max(0.0, x - (origin + i * h) - margin);
    return g * g;
  };
  const auto above = [&](double x, double origin, int i) {
    const double g = std::max(0.0, origin + (i + 1) * h - x - margin);
    return g * g;
  };
  const double gx_lo = below(x_m.x, grid.origin_m.x, ix), gx_hi = above(x_m.x, grid.origin_m.x, ix);
  const double gy_lo = below(x_m.y, grid.origin_m.y, iy), gy_hi = above(x_m.y, grid.origin_m.y, iy);
  const double gz_hi = above(x_m.z, grid.origin_m.z, iz);
  const bool has_left = ix > 0, has_right = ix + 1 < grid.nx;
  runs.count = 0;
  runs.slots = 0;
  for (int z = iz; z <= std::min(iz + 1, grid.nz - 1); ++z)
    for (int y = (z == iz ? iy : std::max(iy - 1, 0)); y <= std::min(iy + 1, grid.ny - 1); ++y) {
      const double row2 = (z == iz ? 0.0 : gz_hi) + (y == iy ? 0.0 : y < iy ? gy_lo : gy_hi);
      const int row = grid.cell_index(ix, y, z);
      const int first = row - static_cast<int>(has_left & (row2 + gx_lo < bound2));
      const int last = row + static_cast<int>(has_right & (row2 + gx_hi < bound2));
      const std::uint32_t start = grid.cell_start[first], stop = grid.cell_start[last + 1];
      const std::uint32_t begin = std::max(start, k + 1);
      // (masks, not a select: GCC turns that back into branches)
      const std::uint32_t keep = 0u - static_cast<std::uint32_t>((row2 < bound2) & (stop > begin));
      const std::uint32_t end = begin + ((stop - begin) & keep);
      runs.begin[runs.count] = begin;
      runs.end[runs.count] = end;
      runs.slots += end - begin;
      runs.count += static_cast<int>(end > begin);
    }
}

/// The same walk slot by slot: visit(m) for every sorted slot m > k in the 27 cells.
template <class Visit>
void for_each_later_in_stencil(const CellGrid& grid, std::uint32_t k, Visit&& visit) {
  for_each_later_run_in_stencil(grid, k, [&](std::uint32_t begin, std::uint32_t end) {
    for (std::uint32_t m = begin; m < end; ++m) visit(m);
  });
}

}  // namespace soilcal::core
