#include "service/cli/run_command.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "core/rigs/presets.hpp"
#include "core/rigs/svg.hpp"
#include "service/cli/arguments.hpp"
#include "service/exec/point_job.hpp"
#include "service/json/rig_json.hpp"

namespace soilcal::service {
using nlohmann::json;

namespace {

json read_json_file(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(what + ": cannot read '" + path + "'");
  try {
    return json::parse(in);
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(what + ": '" + path + "' is not valid JSON: " + e.what());
  }
}

void write_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error("cannot write '" + tmp + "'");
    out << text;
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace

int run_rig_command(const std::vector<std::string>& argv, std::ostream& out) {
  const Arguments args(argv, {"preset", "params", "seed", "svg", "normal-stress", "shapes"}, {"points", "describe"});
  const std::string rig = args.positionals().size() == 1 ? args.positionals()[0] : "";
  if (rig != "aor" && rig != "shear") throw std::invalid_argument("run: which rig? (available: aor, shear)");
  const core::SoilParameters params =
      args.value("params") ? soil_parameters_from_json(read_json_file(*args.value("params"), "--params")) : core::SoilParameters{};
  const core::Preset preset = core::preset_from_name(args.value_or("preset", "quick"));
  const auto seed = static_cast<std::uint64_t>(args.integer("seed", 1, 0, (1L << 62)));
  core::RunControl control;
  control.progress = [](std::string_view phase, double f) {
    std::cerr << "\r" << phase << " " << static_cast<int>(100 * f) << "%   " << std::flush;
  };
  auto write_svg = [&](const std::string& svg) {
    if (!args.value("svg")) return;
    std::ofstream f(*args.value("svg"));
    if (!f) throw std::invalid_argument("--svg: cannot write '" + *args.value("svg") + "'");
    f << svg;
  };
  auto describe = [&](const core::PresetReport& report) {
    std::cerr << "soilcal: " << report.notes << std::endl;
    if (args.has("describe"))
      out << json{{"preset", report.preset}, {"particles", report.particles}, {"mean_radius_m", report.mean_radius_m},
                  {"time_step_s", report.time_step_s}, {"rayleigh_time_step_s", report.rayleigh_time_step_s},
                  {"steps_estimate", report.steps_estimate}, {"expected_wall_s", report.expected_wall_s},
                  {"surface_energy_scale", report.surface_energy_scale}}
                 .dump(2)
          << '\n';
    return args.has("describe");
  };

  if (rig == "aor") {
    const core::AorSpec spec = core::aor_preset(preset, core::shape_mix_from_name(args.value_or("shapes", "spheres")));
    if (describe(core::describe_aor(spec, params))) return 0;
    const core::AorResult r = core::run_aor(spec, params, seed, control);
    std::cerr << '\n';
    if (r.ok) write_svg(core::aor_svg(r));
    out << to_json(r, args.has("points")).dump(2) << '\n';
    return r.ok ? 0 : 3;
  }
  // Direct shear: one test per normal stress (kPa), Mohr-Coulomb fit of the peaks.
  std::vector<double> sigma_Pa;
  std::stringstream list(args.value_or("normal-stress", "50,100,200,300"));
  for (std::string item; std::getline(list, item, ',');) {
    double kPa = 0;
    try {
      kPa = std::stod(item);
    } catch (const std::exception&) {
      kPa = -1;
    }
    if (!(kPa > 0 && kPa <= 5000)) throw std::invalid_argument("--normal-stress: '" + item + "' must be a stress in (0, 5000] kPa");
    sigma_Pa.push_back(1e3 * kPa);
  }
  const core::ShearSpec spec = core::shear_preset(preset);
  if (describe(core::describe_shear(spec, params, sigma_Pa.front()))) return 0;
  const core::ShearSeriesResult r = core::run_shear_series(spec, params, sigma_Pa, seed, control);
  std::cerr << '\n';
  if (r.ok) write_svg(core::shear_svg(r));
  out << to_json(r).dump(2) << '\n';
  return r.ok ? 0 : 3;
}

int run_point_command(const std::vector<std::string>& argv) {
  const Arguments args(argv, {"spec", "out"}, {});
  if (!args.value("spec") || !args.value("out")) throw std::invalid_argument("run-point: --spec and --out are required");
  const PointJob job = point_job_from_json(read_json_file(*args.value("spec"), "--spec"));
  const std::atomic<bool> never{false};
  const PointResult r = run_point(job, {}, never);
  write_atomically(*args.value("out"), to_json(r).dump());
  return r.ok ? 0 : 3;
}

}  // namespace soilcal::service
