#pragma once
#include <ostream>
#include <string>
#include <vector>

namespace soilcal::service {

/// `soilcal run aor|shear --preset quick|paper [--params p.json] [--seed S] [--threads N]
/// [--svg F] [--vtk DIR [--vtk-every S]] [--points]`: one rig run, result JSON on stdout,
/// progress on stderr, ParaView files in DIR (`soilcal run --help` lists them).
int run_rig_command(const std::vector<std::string>& args, std::ostream& out);

/// `soilcal run-point --spec IN.json --out OUT.json`: one design point as an executor (or a
/// Slurm array task) runs it; the result file is written atomically (rename).
int run_point_command(const std::vector<std::string>& args);

}  // namespace soilcal::service
