#include "core/neighbors/cell_grid.hpp"

#include <algorithm>
#include <cmath>

namespace soilcal::core {

std::vector<std::uint32_t> sort_into_cells(const std::vector<Vec3>& positions, double min_cell_size_m, CellGrid& grid) {
  const std::size_t n = positions.size();
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const Vec3& p : positions) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  if (n == 0) lo = hi = Vec3{};
  double h = min_cell_size_m;
  // a stray particle must not make the grid huge: at most ~2 cells per particle (+ a floor)
  const double max_cells = 2.0 * static_cast<double>(n) + 64.0;
  auto cells_for = [&](double size) {
    return (std::floor((hi.x - lo.x) / size) + 1) * (std::floor((hi.y - lo.y) / size) + 1) *
           (std::floor((hi.z - lo.z) / size) + 1);
  };
  while (cells_for(h) > max_cells) h *= 1.26;
  grid.origin_m = lo;
  grid.cell_size_m = h;
  grid.nx = static_cast<int>(std::floor((hi.x - lo.x) / h)) + 1;
  grid.ny = static_cast<int>(std::floor((hi.y - lo.y) / h)) + 1;
  grid.nz = static_cast<int>(std::floor((hi.z - lo.z) / h)) + 1;
  const std::size_t ncell = static_cast<std::size_t>(grid.nx) * grid.ny * grid.nz;

  std::vector<std::uint32_t> cell(n);
  grid.cell_start.assign(ncell + 1, 0);
  const double inv_h = 1.0 / h;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 d = positions[i] - lo;
    const int ix = std::min(grid.nx - 1, static_cast<int>(d.x * inv_h));
    const int iy = std::min(grid.ny - 1, static_cast<int>(d.y * inv_h));
    const int iz = std::min(grid.nz - 1, static_cast<int>(d.z * inv_h));
    cell[i] = static_cast<std::uint32_t>(grid.cell_index(ix, iy, iz));
    ++grid.cell_start[cell[i] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) grid.cell_start[c + 1] += grid.cell_start[c];
  // stable counting sort: slots keep their relative order inside a cell (determinism)
  std::vector<std::uint32_t> fill(grid.cell_start.begin(), grid.cell_start.end() - 1);
  std::vector<std::uint32_t> order(n);
  grid.cell_of.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t k = fill[cell[i]]++;
    order[k] = static_cast<std::uint32_t>(i);
    grid.cell_of[k] = cell[i];
  }
  return order;
}

CellRange cells_overlapping(const CellGrid& grid, const Vec3& lo_m, const Vec3& hi_m) {
  CellRange r;
  if (grid.nx == 0) return r;
  const double inv_h = 1.0 / grid.cell_size_m;  // as sort_into_cells: a particle's cell is trunc((x - origin) inv_h)
  const double lo[3] = {lo_m.x - grid.origin_m.x, lo_m.y - grid.origin_m.y, lo_m.z - grid.origin_m.z};
  const double hi[3] = {hi_m.x - grid.origin_m.x, hi_m.y - grid.origin_m.y, hi_m.z - grid.origin_m.z};
  const int count[3] = {grid.nx, grid.ny, grid.nz};
  for (int k = 0; k < 3; ++k) {
    // (x - origin) inv_h is monotone in x, so lo <= x <= hi brackets the cell of x
    const double a = std::floor(lo[k] * inv_h), b = std::floor(hi[k] * inv_h);
    r.lo[k] = a <= 0.0 ? 0 : (a >= count[k] - 1 ? count[k] - 1 : static_cast<int>(a));
    r.hi[k] = b < 0.0 ? -1 : (b >= count[k] - 1 ? count[k] - 1 : static_cast<int>(b));
  }
  return r;
}

}  // namespace soilcal::core
