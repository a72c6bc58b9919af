// soilcal: DEM calibration service and tools. Subcommands dispatch to service/cli/*; each answers
// --help with its own usage (service/cli/arguments.hpp).
#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/contact/contact_kernels.hpp"
#include "service/build_info.hpp"
#include "service/cli/arguments.hpp"
#include "service/cli/bench_command.hpp"
#include "service/cli/doe_command.hpp"
#include "service/cli/run_command.hpp"
#include "service/cli/serve_command.hpp"
#include "service/cli/synth_command.hpp"

namespace {

const char* kUsage =
    "soilcal - calibration of DEM soil models (Plackett-Burman -> steepest path -> Box-Behnken)\n"
    "usage: soilcal <command> [options]     soilcal <command> --help for its options\n"
    "  serve                     the REST API, campaign pipeline, worker pool and web page\n"
    "  run aor|shear             one angle-of-repose run or direct shear series, JSON on stdout\n"
    "                            (--vtk DIR for ParaView)\n"
    "  synth                     synthetic measurements from the engine with hidden effects\n"
    "  run-point                 one campaign point (what a worker or a Slurm task runs)\n"
    "  bench                     the engine's benchmarks, one JSON line\n"
    "  doe design|analyze|path   designs of experiments and their analysis\n"
    "  --version                 the version and the git commit this binary was built from\n"
    "environment: SOILCAL_CONTACT_KERNEL=portable|avx512 picks the engine's contact kernel\n"
    "  (default avx512 where the CPU has it; both give the same bits, docs/REPRODUCIBILITY.md)\n";

// SOILCAL_CONTACT_KERNEL: the run as on a CPU without AVX-512 (the reproducibility test uses it)
void choose_contact_kernel() {
  if (const char* k = std::getenv("SOILCAL_CONTACT_KERNEL"); k != nullptr && *k != '\0')
    soilcal::core::select_contact_kernel(soilcal::core::contact_kernel_from_name(k));
}

int dispatch(const std::string& command, const std::vector<std::string>& rest) {
  using namespace soilcal::service;
  if (command == "doe") return run_doe_command(rest, std::cout);
  if (command == "serve") return run_serve_command(rest);
  if (command == "run") return run_rig_command(rest, std::cout);
  if (command == "synth") return run_synth_command(rest, std::cout);
  if (command == "run-point") return run_point_command(rest);
  if (command == "bench") return run_bench_command(rest, std::cout);
  throw std::invalid_argument("unknown command '" + command + "'\n" + kUsage);
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    std::cerr << kUsage;
    return 2;
  }
  if (args[0] == "--version" || args[0] == "version") {
    std::cout << "soilcal " << soilcal::service::kVersion << " (git " << soilcal::service::kGitCommit << ")\n";
    return 0;
  }
  try {
    choose_contact_kernel();
    // `soilcal help run` is `soilcal run --help`
    if (args[0] == "help" && args.size() > 1) return dispatch(args[1], {"--help"});
    if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") throw soilcal::service::HelpRequested(kUsage);
    return dispatch(args[0], std::vector<std::string>(args.begin() + 1, args.end()));
  } catch (const soilcal::service::HelpRequested& help) {
    std::cout << (help.usage().empty() ? kUsage : help.usage().c_str());
    return 0;
  } catch (const std::invalid_argument& e) {
    std::cerr << "soilcal: error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "soilcal: internal error: " << e.what() << '\n';
    return 1;
  }
}
