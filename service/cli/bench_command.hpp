#pragma once
#include <ostream>
#include <string>
#include <vector>

namespace soilcal::service {

/// `soilcal bench settle [--jkr] [--dense] [--threads N] [--particles N] [--steps N]`: the settle
/// benchmark of the engine; prints one JSON line (particles, steps, wall_s, particle_steps_per_s).
int run_bench_command(const std::vector<std::string>& args, std::ostream& out);

}  // namespace soilcal::service
