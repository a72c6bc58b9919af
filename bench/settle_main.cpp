// soilcal_bench_settle: runs core::run_settle and prints one JSON line (the same fields as
// `soilcal bench settle`). Usage: soilcal_bench_settle [--jkr] [--dense] [--threads N]
// [--particles N] [--steps N]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include "core/scenes/settle_scene.hpp"

int main(int argc, char** argv) {
  soilcal::core::SettleOptions o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "missing value after %s\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--jkr") o.jkr = true;
    else if (a == "--dense") o.dense = true;
    else if (a == "--threads") o.threads = std::atoi(next());
    else if (a == "--particles") o.particles = std::strtoull(next(), nullptr, 10);
    else if (a == "--steps") o.steps = std::strtoull(next(), nullptr, 10);
    else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }
  try {
    const auto r = soilcal::core::run_settle(o);
    std::printf(
        "{\"particles\": %llu, \"steps\": %llu, \"wall_s\": %.3f, \"cpu_s\": %.3f, \"particle_steps_per_s\": %.4e, "
        "\"contacts\": %llu, \"pair_contacts\": %llu, \"wall_contacts\": %llu, \"neighbor_rebuilds\": %llu, "
        "\"threads\": %d, \"jkr\": %s, \"dense\": %s, \"ok\": %s}\n",
        static_cast<unsigned long long>(r.particles), static_cast<unsigned long long>(r.steps), r.wall_s, r.cpu_s,
        r.particle_steps_per_s, static_cast<unsigned long long>(r.contacts),
        static_cast<unsigned long long>(r.pair_contacts), static_cast<unsigned long long>(r.wall_contacts),
        static_cast<unsigned long long>(r.neighbor_rebuilds), o.threads, o.jkr ? "true" : "false",
        o.dense ? "true" : "false", r.ok ? "true" : "false");
    if (!r.ok) std::fprintf(stderr, "%s\n", r.error.c_str());
    return r.ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
