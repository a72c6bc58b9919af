#pragma once
#include <ostream>
#include <string>
#include <vector>

namespace soilcal::service {

/// `soilcal run aor --preset quick|paper [--params p.json] [--seed S] [--svg F] [--points]`:
/// one rig run, result JSON on stdout.
int run_rig_command(const std::vector<std::string>& args, std::ostream& out);

/// `soilcal run-point --spec IN.json --out OUT.json`: one design point as an executor (or a
/// Slurm array task) runs it; the result file is written atomically (rename).
int run_point_command(const std::vector<std::string>& args);

}  // namespace soilcal::service
