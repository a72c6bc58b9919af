#include "service/cli/synth_command.hpp"

#include <fstream>
#include <stdexcept>

#include "core/rigs/presets.hpp"
#include "service/campaign/synthetic_measurements.hpp"
#include "service/cli/arguments.hpp"

namespace soilcal::service {
using nlohmann::json;

namespace {

const char* kUsage =
    "usage: soilcal synth [options]\n"
    "  synthetic measurements: direct shear tests (and AoR runs) of the engine on a soil with\n"
    "  hidden effects, with noise; prints {\"measurements\", \"truth\", \"simulated\"} as JSON\n"
    "  --preset quick|standard|paper  rig preset (default quick)\n"
    "  --params p.json              the soil's base parameters (default: the paper's centre)\n"
    "  --hidden NAME=VALUE,...      effects the campaign is not told about: an effect candidate\n"
    "                               (bonds=2.5e4 is a bond critical stress in Pa, ...) or any\n"
    "                               soil parameter name (default none)\n"
    "  --normal-stress 50,100,200,300   shear normal stresses, kPa\n"
    "  --specimens N                specimens per normal stress (1..10, default 3)\n"
    "  --noise-kPa X                measurement noise of the shear strengths (default 2)\n"
    "  --aor-replicates N           AoR runs (0..20, default 3)\n"
    "  --aor-noise-deg X            noise of the measured AoR (default 0)\n"
    "  --seed S                     seed of runs and noise (default 1)\n"
    "  --threads N                  simulations at once (1..64, default 1)\n"
    "  --shear-rig preset|fine      the direct shear rig (fine: 1.05 mm spheres, ~10x the cost)\n"
    "  --out FILE                   also write the measurements alone to FILE (ready to POST)\n"
    "  -h, --help                   this text\n";

}  // namespace

int run_synth_command(const std::vector<std::string>& argv, std::ostream& out) {
  const Arguments args(argv,
                       {"preset", "params", "hidden", "normal-stress", "specimens", "noise-kPa", "aor-replicates",
                        "aor-noise-deg", "seed", "threads", "shear-rig", "out"},
                       {}, kUsage);
  if (!args.positionals().empty()) throw std::invalid_argument("synth: no positional arguments expected");
  SynthSpec spec;
  spec.preset = args.value_or("preset", "quick");
  try {
    core::preset_from_name(spec.preset);  // the rigs' names: quick, standard, paper
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument("--preset: '" + spec.preset + "' is not one of quick, standard, paper");
  }
  if (const auto p = args.value("params")) {
    std::ifstream in(*p);
    if (!in) throw std::invalid_argument("--params: cannot read '" + *p + "'");
    try {
      spec.base_parameters = json::parse(in);
    } catch (const json::parse_error& e) {
      throw std::invalid_argument("--params: '" + *p + "' is not valid JSON: " + e.what());
    }
  }
  spec.hidden = parse_hidden_effects(args.value_or("hidden", "none"));
  if (const auto s = args.value("normal-stress")) {
    spec.normal_stress_kPa.clear();
    std::size_t start = 0;
    while (start <= s->size()) {
      const std::size_t end = std::min(s->find(',', start), s->size());
      try {
        spec.normal_stress_kPa.push_back(std::stod(s->substr(start, end - start)));
      } catch (const std::exception&) {
        throw std::invalid_argument("--normal-stress: '" + s->substr(start, end - start) + "' is not a number (kPa)");
      }
      start = end + 1;
    }
  }
  spec.specimens = static_cast<int>(args.integer("specimens", 3, 1, 10));
  spec.noise_kPa = args.number("noise-kPa", 2.0, 0.0, 100.0);
  spec.aor_replicates = static_cast<int>(args.integer("aor-replicates", 3, 0, 20));
  spec.aor_noise_deg = args.number("aor-noise-deg", 0.0, 0.0, 10.0);
  spec.seed = static_cast<std::uint64_t>(args.integer("seed", 1, 0, (1L << 62)));
  spec.threads = static_cast<int>(args.integer("threads", 1, 1, 64));
  spec.shear_rig = args.value_or("shear-rig", "preset");
  const SynthResult r = synthesize(spec);
  if (const auto f = args.value("out")) {
    std::ofstream o(*f);
    if (!o) throw std::invalid_argument("--out: cannot write '" + *f + "'");
    o << r.measurements.dump(2) << '\n';
  }
  out << json{{"measurements", r.measurements}, {"truth", r.truth}, {"simulated", r.simulated}}.dump(2) << '\n';
  return 0;
}

}  // namespace soilcal::service
