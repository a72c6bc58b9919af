// Cost of a mesh wall against the analytic walls (issue 18): the same settled packing of
// spheres held by add_open_box's five rectangles, by a closed box of 12 triangles, and by the
// same box cut into `fine` x `fine` squares a face (12 fine^2 triangles, most far from any
// particle: the bins keep them out of the candidate lists). Prints the wall time per
// particle-step of each, interleaved, min of the repeats.
//   soilcal_bench_mesh_wall [particles=4000] [steps=2000] [repeats=3] [fine=20]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "core/world.hpp"

using namespace soilcal::core;

namespace {

// kind 0: rectangles, 1: 12 triangles, 2: the fine mesh. Returns seconds per particle-step.
double run(int kind, int particles, int steps, int fine) {
  World w;
  w.add_material({"soil", 5e7, 0.3, 2500.0});
  w.add_material({"steel", 2e11, 0.3, 7800.0});
  w.set_pair_properties(0, 0, {0.3, 0.5, 0.1});
  w.set_pair_properties(0, 1, {0.5, 0.5, 0.1});
  const double r = 1e-3;
  const int side = static_cast<int>(std::ceil(std::cbrt(particles / 2.0)));
  const Vec3 lo{0, 0, 0}, hi{2.2 * r * side, 2.2 * r * side, 2.2 * r * 2 * side + 4 * r};
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> jitter(-0.05 * r, 0.05 * r);
  for (int k = 0; k < particles; ++k) {
    const int i = k % side, j = (k / side) % side, l = k / (side * side);
    w.add_sphere({{2.2 * r * (i + 0.5) + jitter(rng), 2.2 * r * (j + 0.5) + jitter(rng), 2.2 * r * (l + 0.5)}, r, 0});
  }
  if (kind == 0) w.add_open_box("box", lo, hi, 1);
  else w.add_mesh("box", box_triangles(lo, hi, kind == 1 ? 1 : fine), 1);
  w.initialize();
  w.advance(0.05);  // fall and pack first
  const auto t0 = std::chrono::steady_clock::now();
  for (int s = 0; s < steps; ++s) w.step();
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return dt / (double(steps) * particles);
}

}  // namespace

int main(int argc, char** argv) {
  const int particles = argc > 1 ? std::atoi(argv[1]) : 4000;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 2000;
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 3;
  const int fine = argc > 4 ? std::atoi(argv[4]) : 20;
  double best[3] = {1e30, 1e30, 1e30};
  for (int k = 0; k < repeats; ++k)
    for (int kind = 0; kind < 3; ++kind) best[kind] = std::min(best[kind], run(kind, particles, steps, fine));
  std::printf("particles %d, steps %d, min of %d (interleaved)\n", particles, steps, repeats);
  std::printf("open box (5 rectangles):     %.1f ns per particle-step\n", 1e9 * best[0]);
  std::printf("closed box, 12 triangles:    %.1f ns per particle-step (%.2fx)\n", 1e9 * best[1], best[1] / best[0]);
  std::printf("closed box, %d triangles: %.1f ns per particle-step (%.2fx)\n", 12 * fine * fine, 1e9 * best[2],
              best[2] / best[0]);
}
