#include "core/scenes/aor_bench.hpp"

#include <chrono>
#include <ctime>
#include <string_view>

#include "core/world.hpp"

namespace soilcal::core {

double process_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

AorBenchResult run_aor_bench(const AorSpec& spec, const SoilParameters& params, std::uint64_t seed) {
  AorBenchResult r;
  constexpr std::array<const char*, 3> names{"filling", "lifting", "settling"};
  for (std::size_t k = 0; k < names.size(); ++k) r.phases[k].name = names[k];
  const auto wall_now = [] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  };
  const double c0 = process_cpu_s(), w0 = wall_now();
  // the phase marks: the first step of a phase starts where the last one ended; filling's start
  // is the first step (set-up, packing and the first neighbour build are not a phase)
  double cpu_mark = 0.0, wall_mark = 0.0;
  std::uint64_t steps_mark = 0, rebuilds_mark = 0, pair_steps_mark = 0, wall_steps_mark = 0;
  bool started = false;
  RunControl control;
  control.progress = [&](std::string_view, double) {
    if (started) return;
    started = true;  // the rig reports "filling" 0 just before its first step
    cpu_mark = process_cpu_s();
    wall_mark = wall_now();
  };
  control.snapshot = [&](std::string_view phase, const World& w) {
    for (AorPhaseCost& p : r.phases) {
      if (phase != p.name) continue;
      const double c = process_cpu_s(), t = wall_now();
      p.cpu_s = c - cpu_mark;
      p.wall_s = t - wall_mark;
      p.steps = w.steps() - steps_mark;
      p.neighbor_rebuilds = w.neighbor_rebuilds() - rebuilds_mark;
      const auto n = static_cast<double>(w.particle_count());
      p.contacts_per_particle = n > 0 ? static_cast<double>(w.contact_count()) / n : 0.0;
      p.wall_contacts_per_particle = n > 0 ? static_cast<double>(w.wall_contact_count()) / n : 0.0;
      const double particle_steps = n * static_cast<double>(p.steps);
      if (particle_steps > 0.0) {
        p.mean_pair_contacts_per_particle =
            static_cast<double>(w.pair_contact_steps() - pair_steps_mark) / particle_steps;
        p.mean_wall_contacts_per_particle =
            static_cast<double>(w.wall_contact_steps() - wall_steps_mark) / particle_steps;
      }
      cpu_mark = c;
      wall_mark = t;
      steps_mark = w.steps();
      rebuilds_mark = w.neighbor_rebuilds();
      pair_steps_mark = w.pair_contact_steps();
      wall_steps_mark = w.wall_contact_steps();
    }
  };
  r.run = run_aor(spec, params, seed, control);
  r.cpu_s = process_cpu_s() - c0;
  r.wall_s = wall_now() - w0;
  return r;
}

}  // namespace soilcal::core
