#include "service/cli/run_command.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "core/rigs/presets.hpp"
#include "core/rigs/svg.hpp"
#include "core/vtk_writer.hpp"
#include "service/cli/arguments.hpp"
#include "service/cli/console_progress.hpp"
#include "service/cli/tillage_command.hpp"
#include "service/exec/point_job.hpp"
#include "service/json/rig_json.hpp"

namespace soilcal::service {
using nlohmann::json;

namespace {

void write_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error("cannot write '" + tmp + "'");
    out << text;
  }
  std::filesystem::rename(tmp, path);
}

const char* kRunUsage =
    "usage: soilcal run aor|shear [options]   (soilcal run tillage --help: the tillage rig)\n"
    "  one angle-of-repose run (aor) or direct shear series (shear); the result JSON on stdout,\n"
    "  progress on stderr\n"
    "  --preset quick|standard|paper  particle size and protocol (quick: a smoke test of ~10 s)\n"
    "  --params p.json             soil parameters (default: the centre of the paper's ranges)\n"
    "  --seed S                    packing seed (default 1)\n"
    "  --shapes spheres|mix|ellipsoids|cones   particle shapes (aor)\n"
    "  --normal-stress 50,100,200,300          normal stresses in kPa (shear, at least 2)\n"
    "  --threads N                 engine threads (default 1)\n"
    "  --rolling epsd|type_a       rolling resistance (default epsd; type_a: EDEM's, the paper's)\n"
    "  --shear-rig preset|fine     shear: the preset's spheres, or 1.05 mm (~4x less scatter, ~10x the cost)\n"
    "  --svg FILE                  a picture of the heap profile or the shear curves\n"
    "  --vtk DIR                   ParaView files in DIR: the state at the end of each phase\n"
    "                              (the last is the final state) as <rig>_particles_NNNNN.vtu\n"
    "                              (radius_m, velocity_m_s, force_N, id, clump_id) and\n"
    "                              <rig>_walls_NNNNN.vtu (tube or box), listed in\n"
    "                              <rig>_particles.pvd and <rig>_walls.pvd (shear: one series\n"
    "                              per normal stress, shear_100kPa_...)\n"
    "  --vtk-every S               also a frame every S seconds of simulated time\n"
    "  --points                    include the heap's particle positions in the JSON (aor)\n"
    "  --describe                  print the run's size and expected time, do not run\n"
    "  -h, --help                  this text\n";

std::vector<double> normal_stresses_Pa(const Arguments& args) {
  std::vector<double> sigma_Pa;
  std::stringstream list(args.value_or("normal-stress", "50,100,200,300"));
  for (std::string item; std::getline(list, item, ',');) {
    double kPa = 0;
    try {
      kPa = std::stod(item);
    } catch (const std::exception&) {
      kPa = -1;
    }
    if (!(kPa > 0 && kPa <= 5000))
      throw std::invalid_argument("--normal-stress: '" + item + "' must be a stress in (0, 5000] kPa");
    sigma_Pa.push_back(1e3 * kPa);
  }
  return sigma_Pa;
}

std::string kPa_label(double sigma_Pa) {
  std::ostringstream s;
  s << sigma_Pa / 1e3 << "kPa";
  return s.str();
}

// --vtk DIR [--vtk-every S]: an observer writing one VtkSeries per run (`stems` by run index).
class VtkRecorder {
 public:
  VtkRecorder(const Arguments& args, std::vector<std::string> stems) : stems_(std::move(stems)) {
    if (!args.value("vtk")) return;
    dir_ = *args.value("vtk");
    every_s_ = args.number("vtk-every", 0.0, 1e-6, 1e3);
    std::error_code ec;
    std::filesystem::create_directories(dir_, ec);
    if (ec || !std::filesystem::is_directory(dir_))
      throw std::invalid_argument("--vtk: cannot create the directory '" + dir_ + "'");
  }
  void attach(core::RunControl& control) {
    if (dir_.empty()) return;
    control.observe_every_s = every_s_;
    control.observer = [this](const core::Observation& o) {
      while (series_.size() <= o.run) series_.emplace_back(dir_, stems_.at(series_.size()));
      series_[o.run].write(o.world);
    };
  }

 private:
  std::vector<std::string> stems_;
  std::string dir_;
  double every_s_ = 0.0;
  std::vector<core::VtkSeries> series_;
};

}  // namespace

int run_rig_command(const std::vector<std::string>& argv, std::ostream& out) {
  // the tillage rig takes its own options (tillage_command.hpp)
  if (!argv.empty() && argv.front() == "tillage") return run_tillage_command({argv.begin() + 1, argv.end()}, out);
  const Arguments args(argv,
                       {"preset", "params", "seed", "svg", "normal-stress", "shapes", "threads", "rolling", "shear-rig",
                        "vtk", "vtk-every"},
                       {"points", "describe"}, kRunUsage);
  const std::string rig = args.positionals().size() == 1 ? args.positionals()[0] : "";
  if (rig != "aor" && rig != "shear")
    throw std::invalid_argument("run: which rig? (available: aor, shear; --help for the usage)");
  if (args.value("vtk-every") && !args.value("vtk")) throw std::invalid_argument("--vtk-every needs --vtk DIR");
  const core::SoilParameters params = args.value("params")
                                          ? soil_parameters_from_json(read_json_file(*args.value("params"), "--params"))
                                          : core::SoilParameters{};
  const core::Preset preset = core::preset_from_name(args.value_or("preset", "quick"));
  const auto seed = static_cast<std::uint64_t>(args.integer("seed", 1, 0, (1L << 62)));
  const int threads = static_cast<int>(args.integer("threads", 1, 1, 256));
  const core::RollingChoice rolling = core::rolling_choice_from_name(args.value_or("rolling", "epsd"));
  ConsoleProgress progress = ConsoleProgress::on_stderr();
  core::RunControl control;
  control.progress = [&](std::string_view phase, double f) { progress.update(phase, f); };
  auto write_svg = [&](const std::string& svg) {
    if (!args.value("svg")) return;
    std::ofstream f(*args.value("svg"));
    if (!f) throw std::invalid_argument("--svg: cannot write '" + *args.value("svg") + "'");
    f << svg;
  };
  auto describe = [&](const core::PresetReport& report) {
    std::cerr << "soilcal: " << report.notes << std::endl;
    if (args.has("describe"))
      out << json{{"preset", report.preset},
                  {"particles", report.particles},
                  {"mean_radius_m", report.mean_radius_m},
                  {"time_step_s", report.time_step_s},
                  {"rayleigh_time_step_s", report.rayleigh_time_step_s},
                  {"steps_estimate", report.steps_estimate},
                  {"expected_wall_s", report.expected_wall_s},
                  {"surface_energy_scale", report.surface_energy_scale}}
                 .dump(2)
          << '\n';
    return args.has("describe");
  };

  if (rig == "aor") {
    core::AorSpec spec = core::aor_preset(preset, core::shape_mix_from_name(args.value_or("shapes", "spheres")));
    spec.threads = threads;
    spec.rolling = rolling;
    if (describe(core::describe_aor(spec, params))) return 0;
    VtkRecorder vtk(args, {"aor"});
    vtk.attach(control);
    const core::AorResult r = core::run_aor(spec, params, seed, control);
    progress.finish();
    if (r.ok) write_svg(core::aor_svg(r));
    out << to_json(r, args.has("points")).dump(2) << '\n';
    return r.ok ? 0 : 3;
  }
  // Direct shear: one test per normal stress (kPa), Mohr-Coulomb fit of the peaks.
  const std::vector<double> sigma_Pa = normal_stresses_Pa(args);
  core::ShearSpec spec =
      core::shear_preset(preset, core::shear_resolution_from_name(args.value_or("shear-rig", "preset")));
  spec.threads = threads;
  spec.rolling = rolling;
  if (describe(core::describe_shear(spec, params, sigma_Pa.front()))) return 0;
  std::vector<std::string> stems;
  for (double s : sigma_Pa) stems.push_back("shear_" + kPa_label(s));
  VtkRecorder vtk(args, stems);
  vtk.attach(control);
  const core::ShearSeriesResult r = core::run_shear_series(spec, params, sigma_Pa, seed, control);
  progress.finish();
  if (const auto envelopes = shear_envelopes(r))
    write_svg(core::shear_svg(r, envelope_line(envelopes->peak), envelope_line(envelopes->residual)));
  out << to_json(r).dump(2) << '\n';
  return r.ok ? 0 : 3;
}

int run_point_command(const std::vector<std::string>& argv) {
  const Arguments args(argv, {"spec", "out"}, {},
                       "usage: soilcal run-point --spec IN.json --out OUT.json\n"
                       "  runs one campaign point (what a worker or a Slurm array task runs): IN.json is the\n"
                       "  point's job (rig, preset, parameters, seed), OUT.json receives its result, written\n"
                       "  atomically (exit 0: ok, 3: the run failed)\n"
                       "  -h, --help   this text\n");
  if (!args.value("spec") || !args.value("out"))
    throw std::invalid_argument("run-point: --spec and --out are required");
  const PointJob job = point_job_from_json(read_json_file(*args.value("spec"), "--spec"));
  const std::atomic<bool> never{false};
  const PointResult r = run_point(job, {}, never);
  write_atomically(*args.value("out"), to_json(r).dump());
  return r.ok ? 0 : 3;
}

}  // namespace soilcal::service
