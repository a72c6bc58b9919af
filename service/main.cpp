// soilcal: DEM calibration service and tools. Subcommands dispatch to service/cli/*.
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "service/cli/doe_command.hpp"

namespace {

const char* kUsage =
    "soilcal - calibration of DEM soil models (Plackett-Burman -> steepest path -> Box-Behnken)\n"
    "usage: soilcal <command> [options]\n"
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
    throw std::invalid_argument("unknown command '" + args[0] + "'\n" + kUsage);
  } catch (const std::invalid_argument& e) {
    std::cerr << "soilcal: error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "soilcal: internal error: " << e.what() << '\n';
    return 1;
  }
}
