// Draft-force benchmark of the default tillage bin (issue 18): one run of core::run_tillage on
// Table 6 soil, printing particles, steps, wall and CPU time, cost per particle-step, the
// stationary draft, vertical and lateral forces and the force series.
//   soilcal_bench_tillage [depth_m=0.03] [speed_m_s=0.5] [seed=1] [--series]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>

#include "core/rigs/tillage_rig.hpp"

using namespace soilcal::core;

int main(int argc, char** argv) {
  TillageSpec spec;
  if (argc > 1) spec.working_depth_m = std::atof(argv[1]);
  if (argc > 2) spec.speed_m_s = std::atof(argv[2]);
  const std::uint64_t seed = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 1;
  const bool series = argc > 4 && std::string(argv[4]) == "--series";
  const std::clock_t c0 = std::clock();
  const TillageResult r = run_tillage(spec, SoilParameters{}, seed);
  const double cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  if (!r.ok) {
    std::fprintf(stderr, "failed: %s\n", r.error.c_str());
    return 1;
  }
  const double particle_steps = static_cast<double>(r.particles) * static_cast<double>(r.steps);
  std::printf(
      "{\"depth_m\": %g, \"speed_m_s\": %g, \"seed\": %llu, \"particles\": %zu, \"steps\": %llu, "
      "\"wall_s\": %.3f, \"cpu_s\": %.3f, \"cpu_ns_per_particle_step\": %.1f, \"surface_z_m\": %.4f, "
      "\"bulk_density_kg_m3\": %.0f, \"draft_N\": %.3f, \"draft_sd_N\": %.3f, \"vertical_N\": %.3f, "
      "\"vertical_sd_N\": %.3f, \"lateral_N\": %.3f, \"lateral_sd_N\": %.3f, \"samples\": %zu}\n",
      spec.working_depth_m, spec.speed_m_s, static_cast<unsigned long long>(seed), r.particles,
      static_cast<unsigned long long>(r.steps), r.wall_s, cpu_s, 1e9 * cpu_s / particle_steps, r.surface_z_m,
      r.bulk_density_kg_m3, r.draft_N.mean, r.draft_N.sd, r.vertical_N.mean, r.vertical_N.sd, r.lateral_N.mean,
      r.lateral_N.sd, r.draft_N.samples);
  if (series)
    for (const TillageSample& s : r.series)
      std::printf("%.4f %.4f %.4f %.4f %.4f\n", s.time_s, s.distance_m, s.draft_N, s.vertical_N, s.lateral_N);
}
