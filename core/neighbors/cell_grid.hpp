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

/// The same walk slot by slot: visit(m) for every sorted slot m > k in the 27 cells.
template <class Visit>
void for_each_later_in_stencil(const CellGrid& grid, std::uint32_t k, Visit&& visit) {
  for_each_later_run_in_stencil(grid, k, [&](std::uint32_t begin, std::uint32_t end) {
    for (std::uint32_t m = begin; m < end; ++m) visit(m);
  });
}

}  // namespace soilcal::core
