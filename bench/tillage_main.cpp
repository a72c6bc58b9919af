// Draft-force benchmark of the default tillage bin (issue 18): one run of core::run_tillage on
// Table 6 soil, printing particles, steps, wall and CPU time, cost per particle-step, the
// stationary draft, vertical and lateral forces and the force series.
//   soilcal_bench_tillage [depth_m=0.03] [speed_m_s=0.5] [seed=1] [--preset quick|standard|paper|custom]
//                         [--density KG_M3] [--max-stress PA] [--no-compaction] [--bonds]
//                         [--rolling epsd|type_a] [--skin FRACTION] [--series] [--out DIR]
// Prints the cost of each phase and the furrow on stderr.
// --preset: the bin at that preset's coarse graining (tillage_preset, default quick); custom: the
// TillageSpec defaults (4 mm spheres, surface energy as given).
// --out writes DIR/tillage.svg (forces and furrow) and, at the end of the fill, the compaction
// and the pull,
// DIR/tillage_<phase>_{particles,walls,tool}.vtk for ParaView.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

#include "core/rigs/presets.hpp"
#include "core/rigs/svg.hpp"
#include "core/rigs/tillage_rig.hpp"
#include "core/vtk_writer.hpp"
#include "core/walls/mesh_vtk.hpp"

using namespace soilcal::core;

int main(int argc, char** argv) {
  std::vector<std::string> positional;
  std::string preset = "quick", out_dir, rolling;
  double skin = 0.0;
  bool series = false, compact = true, bonds = false;
  double density = 0.0, max_stress = 0.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--series") series = true;
    else if (a == "--out" && i + 1 < argc) out_dir = argv[++i];
    else if (a == "--preset" && i + 1 < argc) preset = argv[++i];
    else if (a == "--density" && i + 1 < argc) density = std::atof(argv[++i]);
    else if (a == "--max-stress" && i + 1 < argc) max_stress = std::atof(argv[++i]);
    else if (a == "--no-compaction") compact = false;
    else if (a == "--bonds") bonds = true;
    else if (a == "--rolling" && i + 1 < argc) rolling = argv[++i];
    else if (a == "--skin" && i + 1 < argc) skin = std::atof(argv[++i]);
    else positional.push_back(a);
  }
  TillageSpec spec = preset == "custom" ? TillageSpec{} : tillage_preset(preset_from_name(preset));
  if (positional.size() > 0) spec.working_depth_m = std::atof(positional[0].c_str());
  if (positional.size() > 1) spec.speed_m_s = std::atof(positional[1].c_str());
  if (!rolling.empty()) spec.rolling = rolling_choice_from_name(rolling);
  if (skin > 0.0) spec.skin_fraction = skin;
  if (!compact) spec.compaction.reset();
  else {
    if (density > 0.0) spec.compaction->target_bulk_density_kg_m3 = density;
    if (max_stress > 0.0) spec.compaction->max_stress_Pa = max_stress;
  }
  const std::uint64_t seed = positional.size() > 2 ? std::strtoull(positional[2].c_str(), nullptr, 10) : 1;
  RunControl control;
  if (!out_dir.empty())
    control.snapshot = [&](std::string_view phase, const World& world) {
      write_snapshot_vtk(out_dir + "/tillage_" + std::string(phase), world);
    };
  // the cost of each phase: CPU, steps, neighbour rebuilds and contacts at its end
  struct PhaseCost {
    std::string phase;
    double cpu_s;
    std::uint64_t steps, rebuilds;
    std::size_t pair_contacts, wall_contacts;
  };
  std::vector<PhaseCost> phases;
  const std::clock_t c0 = std::clock();
  control.observer = [&](const Observation& o) {
    if (!o.phase_end) return;
    phases.push_back({std::string(o.phase), static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC, o.world.steps(),
                      o.world.neighbor_rebuilds(), o.world.pair_contact_count(), o.world.wall_contact_count()});
  };
  SoilParameters soil;                  // Table 6
  if (bonds) soil.bonds_enabled = 1.0;  // Table 6 bonds (Liu et al. 2023, Sec. 3.5)
  const TillageResult r = run_tillage(spec, soil, seed, control);
  if (!out_dir.empty()) std::ofstream(out_dir + "/tillage.svg") << tillage_svg(r);
  const double cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  if (!r.ok) {
    std::fprintf(stderr, "failed: %s\n", r.error.c_str());
    return 1;
  }
  const double particle_steps = static_cast<double>(r.particles) * static_cast<double>(r.steps);
  std::printf(
      "{\"preset\": \"%s\", \"depth_m\": %g, \"speed_m_s\": %g, \"seed\": %llu, \"particles\": %zu, \"steps\": %llu, "
      "\"wall_s\": %.3f, \"cpu_s\": %.3f, \"cpu_ns_per_particle_step\": %.1f, \"surface_z_m\": %.4f, "
      "\"bulk_density_kg_m3\": %.0f, \"fill_bulk_density_kg_m3\": %.0f, \"compaction_presses\": %d, "
      "\"compaction_time_s\": %.3f, \"compaction_peak_stress_Pa\": %.0f, \"bonds_formed\": %zu, "
      "\"bonds_broken\": %zu, \"draft_N\": %.3f, \"draft_sd_N\": %.3f, "
      "\"vertical_N\": %.3f, "
      "\"vertical_sd_N\": %.3f, \"lateral_N\": %.3f, \"lateral_sd_N\": %.3f, \"samples\": %zu}\n",
      spec.preset.c_str(), spec.working_depth_m, spec.speed_m_s, static_cast<unsigned long long>(seed), r.particles,
      static_cast<unsigned long long>(r.steps), r.wall_s, cpu_s, 1e9 * cpu_s / particle_steps, r.surface_z_m,
      r.bulk_density_kg_m3, r.compaction.fill_bulk_density_kg_m3, r.compaction.presses, r.compaction.time_s,
      r.compaction.peak_stress_Pa, r.bonds_formed, r.bonds_broken, r.draft_N.mean, r.draft_N.sd, r.vertical_N.mean,
      r.vertical_N.sd, r.lateral_N.mean, r.lateral_N.sd, r.draft_N.samples);
  PhaseCost last{"start", 0.0, 0, 0, 0, 0};
  for (const PhaseCost& p : phases) {
    const double steps = static_cast<double>(p.steps - last.steps);
    if (steps == 0.0) continue;  // a phase with nothing to do (the fill already at the target density)
    std::fprintf(
        stderr,
        "  %-11s %6.0f steps %6.2f s CPU %6.1f ns/particle-step, a rebuild every %5.1f steps, %zu pair and %zu wall "
        "contacts\n",
        p.phase.c_str(), steps, p.cpu_s - last.cpu_s,
        1e9 * (p.cpu_s - last.cpu_s) / (steps * static_cast<double>(r.particles)),
        steps / static_cast<double>(std::max<std::uint64_t>(1, p.rebuilds - last.rebuilds)), p.pair_contacts,
        p.wall_contacts);
    last = p;
  }
  std::fprintf(stderr, "  furrow (y mm: before -> after mm):");
  for (std::size_t k = 0; k < r.furrow.y_m.size(); ++k)
    std::fprintf(stderr, " %.0f: %.0f -> %.0f", 1e3 * r.furrow.y_m[k], 1e3 * r.furrow.before_z_m[k],
                 1e3 * r.furrow.after_z_m[k]);
  std::fprintf(stderr, "\n");
  for (const std::string& w : r.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  if (series)
    for (const TillageSample& s : r.series)
      std::printf("%.4f %.4f %.4f %.4f %.4f\n", s.time_s, s.distance_m, s.draft_N, s.vertical_N, s.lateral_N);
}
