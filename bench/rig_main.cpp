// soilcal_bench_rig: times one AoR run or one direct-shear point of a preset and prints one JSON
// line (wall and process CPU time, particles, steps, the result). The knobs are the ones the
// rig benchmark of issue 4 varies: threads, settling threshold, time-step fraction, Verlet skin.
//
// Usage: soilcal_bench_rig aor|shear [--preset quick|paper] [--seed S] [--threads N]
//          [--settle-ke-scale F] [--dt-fraction F] [--skin-fraction F] [--normal-stress kPa]
//          [--shapes spheres|mix] [--params table6|pb-center] [--short]
// --short caps lifting at 0.1 s and the final settling at 0.05 s (for callgrind; the AoR of such
// a run is meaningless). aor_deg is printed with 17 digits: equal digits mean the same trajectory.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "core/rigs/presets.hpp"
#include "core/scenes/aor_bench.hpp"

namespace {

double cpu_s() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

std::string list(const std::vector<std::optional<double>>& v) {
  std::string s;
  char buf[32];
  for (const auto& x : v) {
    if (!s.empty()) s += ", ";
    if (x) {
      std::snprintf(buf, sizeof buf, "%.2f", *x);
      s += buf;
    } else {
      s += "null";
    }
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace soilcal::core;
  if (argc < 2) {
    std::fprintf(stderr, "usage: soilcal_bench_rig aor|shear [options]\n");
    return 2;
  }
  const std::string rig = argv[1];
  std::string preset = "paper", shapes = "spheres", params_name = "table6";
  std::uint64_t seed = 1;
  int threads = 1;
  double ke_scale = 1.0, sigma_kPa = 100.0;
  std::optional<double> dt_fraction, skin_fraction;
  bool short_run = false;  // filling, then 0.1 s of lifting and 0.05 s of settling (profilers)
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "missing value after %s\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--preset") preset = next();
    else if (a == "--seed") seed = std::strtoull(next(), nullptr, 10);
    else if (a == "--threads") threads = std::atoi(next());
    else if (a == "--settle-ke-scale") ke_scale = std::atof(next());
    else if (a == "--dt-fraction") dt_fraction = std::atof(next());
    else if (a == "--skin-fraction") skin_fraction = std::atof(next());
    else if (a == "--normal-stress") sigma_kPa = std::atof(next());
    else if (a == "--shapes") shapes = next();
    else if (a == "--params") params_name = next();
    else if (a == "--short") short_run = true;
    else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }
  try {
    const Preset p = preset_from_name(preset);
    const SoilParameters params = params_name == "pb-center" ? pb_center() : SoilParameters{};
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpu_s();
    if (rig == "aor") {
      AorSpec spec = aor_preset(p, shape_mix_from_name(shapes));
      spec.threads = threads;
      spec.fill_settle.ke_per_particle_J *= ke_scale;
      spec.final_settle.ke_per_particle_J *= ke_scale;
      if (dt_fraction) spec.time_step_fraction = *dt_fraction;
      if (skin_fraction) spec.skin_fraction = *skin_fraction;
      if (short_run) {
        spec.max_lift_time_s = 0.1;
        spec.final_settle.max_time_s = spec.final_settle.min_time_s = 0.05;
      }
      const AorBenchResult b = run_aor_bench(spec, params, seed);
      const AorResult& r = b.run;
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::string phases;
      for (const AorPhaseCost& ph : b.phases) {
        char buf[512];
        std::snprintf(buf, sizeof buf,
                      "%s\"%s\": {\"steps\": %llu, \"cpu_s\": %.3f, \"ns_per_particle_step\": %.1f, "
                      "\"contacts_per_particle\": %.3f, \"wall_contacts_per_particle\": %.3f, "
                      "\"mean_pair_contacts_per_particle\": %.4f, "
                      "\"mean_wall_contacts_per_particle\": %.4f, \"neighbor_rebuilds\": %llu}",
                      phases.empty() ? "" : ", ", ph.name, static_cast<unsigned long long>(ph.steps), ph.cpu_s,
                      ph.ns_per_particle_step(r.sphere_count), ph.contacts_per_particle, ph.wall_contacts_per_particle,
                      ph.mean_pair_contacts_per_particle, ph.mean_wall_contacts_per_particle,
                      static_cast<unsigned long long>(ph.neighbor_rebuilds));
        phases += buf;
      }
      std::printf(
          "{\"rig\": \"aor\", \"preset\": \"%s\", \"shapes\": \"%s\", \"seed\": %llu, \"threads\": %d, "
          "\"ke_scale\": %g, \"dt_fraction\": %g, \"skin_fraction\": %g, \"ok\": %s, \"particles\": %zu, "
          "\"spheres\": %zu, \"steps\": %llu, \"time_step_s\": %.4g, \"sim_time_s\": %.4f, \"fill_time_s\": %.4f, "
          "\"lift_time_s\": %.4f, \"settle_time_s\": %.4f, \"fill_settled\": %s, \"final_settled\": %s, "
          "\"wall_s\": %.2f, \"cpu_s\": %.2f, \"aor_deg\": %.17g, \"aor_sd_deg\": %.3f, \"silhouette_deg\": %.3f, "
          "\"sectors_deg\": [%s], \"silhouette_flanks_deg\": [%s], \"clumps\": %zu, \"phases\": {%s}, \"error\": "
          "\"%s\"}\n",
          preset.c_str(), shapes.c_str(), static_cast<unsigned long long>(seed), threads, ke_scale,
          spec.time_step_fraction, spec.skin_fraction.value_or(0.2), r.ok ? "true" : "false", r.particles,
          r.sphere_count, static_cast<unsigned long long>(r.steps), r.time_step_s, r.sim_time_s, r.fill_time_s,
          r.lift_time_s, r.settle_time_s, r.fill_settled ? "true" : "false", r.final_settled ? "true" : "false", wall,
          cpu_s() - c0, r.aor_deg, r.aor_sd_deg, r.silhouette_deg, list(r.sectors_deg).c_str(),
          list(r.silhouette_flanks_deg).c_str(), r.clump_count, phases.c_str(), r.error.c_str());
      return r.ok ? 0 : 3;
    }
    if (rig == "shear") {
      ShearSpec spec = shear_preset(p);
      spec.threads = threads;
      spec.fill_settle.ke_per_particle_J *= ke_scale;
      if (dt_fraction) spec.time_step_fraction = *dt_fraction;
      const ShearResult r = run_shear(spec, params, 1e3 * sigma_kPa, seed);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf(
          "{\"rig\": \"shear\", \"preset\": \"%s\", \"seed\": %llu, \"threads\": %d, \"normal_stress_kPa\": %g, "
          "\"ok\": %s, \"particles\": %zu, \"steps\": %llu, \"time_step_s\": %.4g, \"sim_time_s\": %.4f, "
          "\"wall_s\": %.2f, \"cpu_s\": %.2f, \"peak_shear_kPa\": %.3f, \"error\": \"%s\"}\n",
          preset.c_str(), static_cast<unsigned long long>(seed), threads, sigma_kPa, r.ok ? "true" : "false",
          r.particles, static_cast<unsigned long long>(r.steps), r.time_step_s, r.sim_time_s, wall, cpu_s() - c0,
          r.peak_shear_Pa / 1e3, r.error.c_str());
      return r.ok ? 0 : 3;
    }
    std::fprintf(stderr, "unknown rig '%s' (aor, shear)\n", rig.c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "soilcal_bench_rig: %s\n", e.what());
    return 2;
  }
}
