// soilcal: DEM calibration service and tools. Subcommands dispatch to service/cli/*.
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "service/cli/bench_command.hpp"
#include "service/cli/doe_command.hpp"
#include "service/cli/synth_command.hpp"
#include "service/cli/run_command.hpp"
#include "service/cli/serve_command.hpp"

namespace {

const char* kUsage =
    "soilcal - calibration of DEM soil models (Plackett-Burman -> steepest path -> Box-Behnken)\n"
    "usage: soilcal <command> [options]\n"
    "  serve [--host 127.0.0.1] [--port 8080] [--db soilcal.sqlite] [--workers N] [--token T]\n"
    "        [--slurm-workdir DIR [--slurm-partition P] [--slurm-time HH:MM:SS] [--slurm-cpus N]\n"
    "         [--slurm-mem 1G] [--slurm-parallel K] [--slurm-sbatch-arg ARG]]\n"
    "                            the REST API, campaign pipeline, worker pool and web page\n"
    "  run aor|shear --preset quick|paper [--params p.json] [--seed S] [--svg F] [--describe]\n"
    "        [--shapes spheres|mix|ellipsoids|cones] (aor) [--normal-stress 50,100,200,300] (shear, kPa)\n"
    "        [--points] [--normal-stress 50,100,200,300]\n"
    "                            one angle-of-repose run or direct shear series, JSON on stdout\n"
    "  synth [--params p.json] [--hidden bonds=2.5e4,...] [--normal-stress 50,100,200,300]\n"
    "        [--specimens 3] [--noise-kPa 2] [--aor-replicates 3] [--seed S] [--threads N] [--out F]\n"
    "                            synthetic measurements from the engine with hidden effects\n"
    "  run-point --spec IN.json --out OUT.json\n"
    "                            one campaign point (what a worker or a Slurm task runs)\n"
    "  bench settle [--jkr] [--dense] [--threads N] [--particles N] [--steps N]\n"
    "                            the engine's settle benchmark, one JSON line\n"
    "  doe design|analyze|path   designs of experiments and their analysis (soilcal doe for help)\n";

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "help") {
    std::cout << kUsage;
    return args.empty() ? 2 : 0;
  }
  try {
    const std::vector<std::string> rest(args.begin() + 1, args.end());
    if (args[0] == "doe") return soilcal::service::run_doe_command(rest, std::cout);
    if (args[0] == "serve") return soilcal::service::run_serve_command(rest);
    if (args[0] == "run") return soilcal::service::run_rig_command(rest, std::cout);
    if (args[0] == "synth") return soilcal::service::run_synth_command(rest, std::cout);
    if (args[0] == "run-point") return soilcal::service::run_point_command(rest);
    if (args[0] == "bench") return soilcal::service::run_bench_command(rest, std::cout);
    throw std::invalid_argument("unknown command '" + args[0] + "'\n" + kUsage);
  } catch (const std::invalid_argument& e) {
    std::cerr << "soilcal: error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "soilcal: internal error: " << e.what() << '\n';
    return 1;
  }
}
