#pragma once
#include <ostream>
#include <string>
#include <vector>

namespace soilcal::service {

/// `soilcal doe design|analyze|path ...`. Returns the process exit code; writes results to `out`.
/// Throws std::invalid_argument with a message naming the problem on bad input.
int run_doe_command(const std::vector<std::string>& args, std::ostream& out);

}  // namespace soilcal::service
