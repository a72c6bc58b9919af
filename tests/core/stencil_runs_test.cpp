// The rebuild walks each slot's stencil without the cells wholly beyond its bound
// (core/neighbors/cell_grid.hpp later_runs_near). The pair list is the same only if no slot within
// the bound is left out and the slots come in the full walk's order: these tests compare the two
// walks on random scenes, and on one whose spheres sit on the cells' faces.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/neighbors/cell_grid.hpp"

namespace soilcal::core {
namespace {

// For each slot k: the later slots within `bound_m` by the full walk and by later_runs_near, in
// walk order; the trimmed walk must give the same slots and never more candidates.
void expect_the_same_slots(const std::vector<Vec3>& x, double cell_m, double bound_m) {
  CellGrid grid;
  const std::vector<std::uint32_t> order = sort_into_cells(x, cell_m, grid);
  std::vector<Vec3> pos(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) pos[k] = x[order[k]];
  const double bound2 = bound_m * bound_m;
  std::size_t full_walk = 0, trimmed_walk = 0;
  for (std::uint32_t k = 0; k < pos.size(); ++k) {
    std::vector<std::uint32_t> full, trimmed;
    for_each_later_in_stencil(grid, k, [&](std::uint32_t j) {
      ++full_walk;
      if (norm_squared(pos[j] - pos[k]) < bound2) full.push_back(j);
    });
    StencilRuns runs;
    later_runs_near(grid, k, pos[k], bound_m, runs);
    std::uint32_t slots = 0;
    for (int r = 0; r < runs.count; ++r) {
      ASSERT_LT(runs.begin[r], runs.end[r]);
      for (std::uint32_t j = runs.begin[r]; j < runs.end[r]; ++j) {
        ++slots;
        if (norm_squared(pos[j] - pos[k]) < bound2) trimmed.push_back(j);
      }
    }
    EXPECT_EQ(slots, runs.slots);
    trimmed_walk += slots;
    ASSERT_EQ(trimmed, full) << "slot " << k;
  }
  EXPECT_LT(trimmed_walk, full_walk);
}

TEST(StencilRuns, TheTrimmedWalkKeepsEverySlotWithinTheBoundInOrder) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.02, 0.02);
  for (const double bound_m : {0.0031, 0.0040}) {  // under the cell, and the cell itself
    std::vector<Vec3> x(4000);
    for (Vec3& p : x) p = {u(rng), u(rng), 0.5 * u(rng)};
    expect_the_same_slots(x, 0.004, bound_m);
  }
}

TEST(StencilRuns, SpheresOnTheCellFacesAreKept) {
  // a lattice of the cell size: every sphere on a face of its cell (up to the binning's rounding)
  std::vector<Vec3> x;
  const double h = 0.004;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j)
      for (int k = 0; k < 12; ++k) x.push_back({i * h, j * h, k * h});
  expect_the_same_slots(x, h, h);
  expect_the_same_slots(x, h, std::nextafter(h, 1.0));
}

}  // namespace
}  // namespace soilcal::core
