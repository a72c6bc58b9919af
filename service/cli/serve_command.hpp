#pragma once
#include <string>
#include <vector>

namespace soilcal::service {

/// `soilcal serve [--host H] [--port P] [--db FILE] [--workers N] [--token T] [--web DIR]`:
/// the REST API, the orchestrator and the worker pool until SIGINT/SIGTERM.
int run_serve_command(const std::vector<std::string>& args);

}  // namespace soilcal::service
