#pragma once
/// Uniform cell grid over the particles' bounding box, filled by a counting sort. Used at each
/// neighbour rebuild both to re-sort the particles (cache locality) and to find candidate pairs.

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
std::vector<std::uint32_t> sort_into_cells(const std::vector<Vec3>& positions,
                                           double min_cell_size_m, CellGrid& grid);

}  // namespace soilcal::core
