// soilcal_bench_settle: runs core::run_settle and prints one JSON line (the same fields as
// `soilcal bench settle`). Usage: soilcal_bench_settle [--jkr] [--dense] [--threads N]
// [--particles N] [--steps N] [--rolling-friction MU_R] [--write-data FILE]
// --write-data writes the problem's spheres (the jittered lattice with --dense) as a LIGGGHTS
// data file (atom_style granular) and exits without running: the peer then starts from the
// same packing (bench/write_settle_inputs.sh, settle_dense_liggghts.in).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include "core/scenes/settle_scene.hpp"

namespace {

// LIGGGHTS `read_data` for atom_style granular: "id type diameter density x y z"; the box of
// settle_liggghts.in (x, y to +-half box, z to 0.2 m).
int write_data(const soilcal::core::SettleOptions& o, const std::string& path) {
  const soilcal::core::SettleGeometry g = soilcal::core::settle_geometry(o);
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) {
    std::fprintf(stderr, "cannot write %s\n", path.c_str());
    return 2;
  }
  std::fprintf(f, "soilcal settle packing (dense %d, seed %llu)\n\n%zu atoms\n1 atom types\n\n", o.dense ? 1 : 0,
               static_cast<unsigned long long>(o.seed), g.centres_m.size());
  std::fprintf(f, "%.6f %.6f xlo xhi\n%.6f %.6f ylo yhi\n0.0 0.2 zlo zhi\n\nAtoms\n\n", -g.half_box_m, g.half_box_m,
               -g.half_box_m, g.half_box_m);
  for (std::size_t k = 0; k < g.centres_m.size(); ++k) {
    const auto& x = g.centres_m[k];
    std::fprintf(f, "%zu 1 %.17g 2650 %.17g %.17g %.17g\n", k + 1, 2.0 * g.radius_m, x.x, x.y, x.z);
  }
  return std::fclose(f) == 0 ? 0 : 2;
}

}  // namespace

int main(int argc, char** argv) {
  soilcal::core::SettleOptions o;
  std::string data_path;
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
    else if (a == "--write-data") data_path = next();
    else if (a == "--rolling-friction") o.rolling_friction = std::atof(next());
    else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }
  try {
    if (!data_path.empty()) return write_data(o, data_path);
    const auto r = soilcal::core::run_settle(o);
    std::printf(
        "{\"particles\": %llu, \"steps\": %llu, \"wall_s\": %.3f, \"cpu_s\": %.3f, \"particle_steps_per_s\": %.4e, "
        "\"contacts\": %llu, \"pair_contacts\": %llu, \"wall_contacts\": %llu, \"neighbor_rebuilds\": %llu, "
        "\"mean_pair_contacts_per_particle\": %.4f, \"mean_wall_contacts_per_particle\": %.4f, \"threads\": %d, "
        "\"jkr\": %s, \"dense\": %s, \"rolling_friction\": %g, \"ok\": %s}\n",
        static_cast<unsigned long long>(r.particles), static_cast<unsigned long long>(r.steps), r.wall_s, r.cpu_s,
        r.particle_steps_per_s, static_cast<unsigned long long>(r.contacts),
        static_cast<unsigned long long>(r.pair_contacts), static_cast<unsigned long long>(r.wall_contacts),
        static_cast<unsigned long long>(r.neighbor_rebuilds), r.mean_pair_contacts_per_particle,
        r.mean_wall_contacts_per_particle, o.threads, o.jkr ? "true" : "false", o.dense ? "true" : "false",
        o.rolling_friction, r.ok ? "true" : "false");
    if (!r.ok) std::fprintf(stderr, "%s\n", r.error.c_str());
    return r.ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
