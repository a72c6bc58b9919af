// soilcal_bench_aor_resolution: one AoR run of the quick preset rescaled to another particle
// radius, for the resolution study of issue 14 (bench/aor_resolution.sh, docs/RESOLUTION.md).
// Prints one JSON line: the radius, the surface-energy scaling, CPU and wall time, and the
// result as `soilcal run aor` prints it (every heap estimator under "estimators").
//
// Usage: soilcal_bench_aor_resolution [--radius-mm R] [--gamma-exponent K] [--params FILE]
//          [--surface-energy J_m2] [--seed S] [--threads N] [--heap-out FILE]
//          [--rolling epsd|type_a]
//        soilcal_bench_aor_resolution --remeasure FILE
// --heap-out writes the settled heap (one sphere a line: x y z radius, m); --remeasure reads
// such a file and prints the heap estimators of the current code without simulating (the
// preset's measurement spec), so a changed estimator is re-read on the same heaps.
//
// The rescaling is the presets' own (core/rigs/presets.hpp, aor_spec_at): radii x R / 4 mm
// (the same +-10 % spread), surface energies x (R / 1.5 mm)^K, settling thresholds of a particle
// at 2 % of sqrt(g d) (~R^4), 36 tube facets above 2.75 mm and 48 below. At R = 4 mm, K = 2 this
// is the quick preset bit for bit; at 1.5 mm (any K) the paper one; at 3 mm, K = 1 the standard
// preset apart from its response estimator (the runs print every estimator).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <exception>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>

#include "core/rigs/presets.hpp"
#include "service/json/rig_json.hpp"

namespace {

double cpu_s() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

// The presets' coarse graining at this radius (core/rigs/presets.hpp, aor_spec_at); the 4 mm,
// K = 2 point is the quick preset itself.
soilcal::core::AorSpec rescaled_spec(double radius_m, double gamma_exponent) {
  using namespace soilcal::core;
  AorSpec s = aor_spec_at({radius_m, gamma_exponent, HeapEstimator::sectors});
  if (radius_m == quick_particle_radius_m && gamma_exponent == 2.0) s.preset = "quick";
  return s;
}

void write_heap(const std::string& path, const soilcal::core::AorResult& r) {
  std::ofstream out(path);
  if (!out) throw std::invalid_argument("--heap-out: cannot write '" + path + "'");
  out.precision(9);
  for (std::size_t i = 0; i < r.positions_m.size(); ++i)
    out << r.positions_m[i].x << ' ' << r.positions_m[i].y << ' ' << r.positions_m[i].z << ' ' << r.radii_m[i] << '\n';
}

int remeasure(const std::string& path) {
  using namespace soilcal;
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("--remeasure: cannot read '" + path + "'");
  core::AorResult r;
  core::Vec3 x;
  double radius = 0.0;
  while (in >> x.x >> x.y >> x.z >> radius) r.positions_m.push_back(x), r.radii_m.push_back(radius);
  const core::HeapMeasurement m =
      core::measure_heap(r.positions_m, r.radii_m, core::aor_preset(core::Preset::quick).measure);
  r.ok = m.valid_sectors > 0;
  r.aor_deg = m.aor_deg;
  r.aor_sd_deg = m.aor_sd_deg;
  r.silhouette_deg = m.silhouette_deg;
  r.heap_height_m = m.heap_height_m;
  r.base_radius_m = m.base_radius_m;
  r.estimates = core::heap_estimates(m);
  r.particles = r.positions_m.size();
  nlohmann::json j = service::to_json(r, false);
  j["remeasured"] = path;
  std::cout << j.dump() << '\n';
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace soilcal;
  double radius_mm = 4.0, gamma_exponent = 2.0;
  std::optional<double> surface_energy;
  std::string params_file, heap_out, remeasure_file;
  std::uint64_t seed = 1;
  int threads = 1;
  std::string rolling = "epsd";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "missing value after %s\n", a.c_str());
      return 2;
    }
    const char* v = argv[++i];
    if (a == "--radius-mm") radius_mm = std::atof(v);
    else if (a == "--gamma-exponent") gamma_exponent = std::atof(v);
    else if (a == "--params") params_file = v;
    else if (a == "--surface-energy") surface_energy = std::atof(v);
    else if (a == "--seed") seed = std::strtoull(v, nullptr, 10);
    else if (a == "--threads") threads = std::atoi(v);
    else if (a == "--heap-out") heap_out = v;
    else if (a == "--remeasure") remeasure_file = v;
    else if (a == "--rolling") rolling = v;
    else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }
  try {
    if (!remeasure_file.empty()) return remeasure(remeasure_file);
    if (!(radius_mm >= 0.5 && radius_mm <= 10.0)) throw std::invalid_argument("--radius-mm must be in [0.5, 10]");
    if (!(gamma_exponent >= 0.0 && gamma_exponent <= 3.0))
      throw std::invalid_argument("--gamma-exponent must be in [0, 3]");
    core::SoilParameters params;
    if (!params_file.empty()) {
      std::ifstream in(params_file);
      if (!in) throw std::invalid_argument("--params: cannot read '" + params_file + "'");
      params = service::soil_parameters_from_json(nlohmann::json::parse(in));
    }
    if (surface_energy) core::set_parameter(params, "jkr_surface_energy_J_m2", *surface_energy);
    core::AorSpec spec = rescaled_spec(1e-3 * radius_mm, gamma_exponent);
    spec.threads = threads;
    spec.rolling = core::rolling_choice_from_name(rolling);
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpu_s();
    const core::AorResult r = core::run_aor(spec, params, seed);
    if (!heap_out.empty() && r.ok) write_heap(heap_out, r);
    nlohmann::json j = service::to_json(r, false);
    j["radius_mm"] = radius_mm;
    j["gamma_exponent"] = gamma_exponent;
    j["rolling"] = rolling;
    j["surface_energy_J_m2"] = params.jkr_surface_energy_J_m2;
    j["surface_energy_scale"] = spec.surface_energy_scale;
    j["cpu_s"] = cpu_s() - c0;
    j["bench_wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << j.dump() << '\n';
    return r.ok ? 0 : 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "soilcal_bench_aor_resolution: %s\n", e.what());
    return 2;
  }
}
