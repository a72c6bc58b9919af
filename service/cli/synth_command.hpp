#pragma once
#include <ostream>
#include <string>
#include <vector>

namespace soilcal::service {

/// soilcal synth: synthetic measurements with hidden effects (see synthetic_measurements.hpp).
/// Prints {"measurements": ..., "truth": ..., "simulated": ...}; with --out F writes the
/// measurements alone to F (ready to POST).
int run_synth_command(const std::vector<std::string>& argv, std::ostream& out);

}  // namespace soilcal::service
