#pragma once
#include <ostream>
#include <string>
#include <vector>

namespace soilcal::service {

/// `soilcal bench settle|aor [options]` (usage: `soilcal bench --help`): the engine's settle
/// benchmark (core/scenes/settle_scene.hpp) or one timed angle-of-repose run of a preset
/// (core/scenes/aor_bench.hpp); prints one JSON line.
int run_bench_command(const std::vector<std::string>& args, std::ostream& out);

}  // namespace soilcal::service
