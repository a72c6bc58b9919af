// The rebuild's wall-candidate search looks only at the cells near each wall
// (core/walls/wall.hpp bounds, core/neighbors/cell_grid.hpp cells_overlapping). It must find every
// particle the full scan finds: these tests check the two pieces on random scenes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "core/neighbors/cell_grid.hpp"
#include "core/walls/wall.hpp"

namespace soilcal::core {
namespace {

Vec3 unit(const Vec3& v) { return v * (1.0 / norm(v)); }

bool inside(const Vec3& x, const WallBounds& b) {
  return x.x >= b.lo_m.x && x.x <= b.hi_m.x && x.y >= b.lo_m.y && x.y <= b.hi_m.y && x.z >= b.lo_m.z &&
         x.z <= b.hi_m.z;
}

TEST(WallCells, EveryParticleInABoxIsInItsCellRange) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  std::vector<Vec3> x(3000);
  for (Vec3& p : x) p = {u(rng), u(rng), 0.05 + u(rng)};
  CellGrid grid;
  const std::vector<std::uint32_t> order = sort_into_cells(x, 0.007, grid);
  std::vector<Vec3> sorted(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) sorted[k] = x[order[k]];
  constexpr double inf = std::numeric_limits<double>::infinity();
  for (int trial = 0; trial < 200; ++trial) {
    Vec3 a{u(rng), u(rng), 0.05 + u(rng)}, b{u(rng), u(rng), 0.05 + u(rng)};
    WallBounds box{{std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)},
                   {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)}};
    if (trial % 4 == 1) box.lo_m.z = -inf;  // half-spaces, as a plane wall's bounds
    if (trial % 4 == 2) box.hi_m = {inf, inf, box.hi_m.z};
    if (trial % 4 == 3) box.lo_m.x -= 1.0;   // beyond the grid
    const CellRange r = cells_overlapping(grid, box.lo_m, box.hi_m);
    for (std::size_t k = 0; k < sorted.size(); ++k) {
      if (!inside(sorted[k], box)) continue;
      const int c = static_cast<int>(grid.cell_of[k]);
      const int ix = c % grid.nx, iy = (c / grid.nx) % grid.ny, iz = c / (grid.nx * grid.ny);
      ASSERT_TRUE(ix >= r.lo[0] && ix <= r.hi[0] && iy >= r.lo[1] && iy <= r.hi[1] && iz >= r.lo[2] && iz <= r.hi[2])
          << "trial " << trial << " particle " << k;
    }
  }
}

TEST(WallCells, BoundsHoldTheWholeWall) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const Vec3 n = unit(Vec3{u(rng), u(rng), u(rng)});
    const Vec3 axis_u = unit(cross(n, Vec3{u(rng), u(rng), u(rng)}));
    const RectangleWall rect{{u(rng), u(rng), u(rng)}, n, axis_u, 0.5 + u(rng) * 0.4, 0.5 + u(rng) * 0.4};
    const CylinderWall cyl{{u(rng), u(rng), u(rng)}, n, 0.3 + 0.2 * u(rng), 0.5 + 0.4 * u(rng)};
    const WallBounds br = bounds(rect), bc = bounds(cyl);
    const Vec3 v = cross(n, axis_u);  // also a unit vector normal to the cylinder axis
    for (int k = 0; k < 50; ++k) {
      const Vec3 on_rect = rect.center_m + (rect.half_length_u_m * u(rng)) * axis_u + (rect.half_length_v_m * u(rng)) * v;
      EXPECT_TRUE(inside(on_rect, br));
      const double phi = std::numbers::pi * u(rng);
      const Vec3 radial = std::cos(phi) * axis_u + std::sin(phi) * v;
      const Vec3 on_cyl = cyl.center_m + (cyl.half_length_m * u(rng)) * n + cyl.radius_m * radial;
      EXPECT_TRUE(inside(on_cyl, bc));
    }
  }
  // an axis-aligned plane bounds its coordinate on the particles' side only
  const WallBounds floor = bounds(PlaneWall{{0, 0, 0.1}, {0, 0, 1}});
  EXPECT_EQ(floor.hi_m.z, 0.1);
  EXPECT_TRUE(std::isinf(floor.lo_m.z) && std::isinf(floor.hi_m.x) && std::isinf(floor.lo_m.y));
  const WallBounds tilted = bounds(PlaneWall{{0, 0, 0}, unit(Vec3{0, 1, 1})});
  EXPECT_TRUE(std::isinf(tilted.hi_m.y) && std::isinf(tilted.hi_m.z));
}

}  // namespace
}  // namespace soilcal::core
