#pragma once
/// Runs a command as a child process and collects what it prints: the Slurm clients (sbatch,
/// squeue, sacct, scancel) and anything else the service starts and waits for.

#include <string>
#include <vector>

namespace soilcal::service {

struct CommandOutput {
  int status = 0;  ///< exit status; 127: could not be started, 124: timed out, 128 + N: signal N
  std::string out, err;
};

/// Runs argv (argv[0] found on PATH) with stdin from /dev/null, reading stdout and stderr until
/// both close. A child still running after timeout_s is killed (SIGKILL) and status is 124.
CommandOutput run_command(const std::vector<std::string>& argv, double timeout_s = 60);

}  // namespace soilcal::service
