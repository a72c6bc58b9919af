#include "service/cli/bench_command.hpp"

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/contact/contact_kernels.hpp"
#include "core/rigs/presets.hpp"
#include "core/scenes/aor_bench.hpp"
#include "core/scenes/settle_scene.hpp"
#include "core/world.hpp"
#include "service/cli/arguments.hpp"

namespace soilcal::service {
namespace {

const char* kBenchUsage =
    "usage: soilcal bench settle|aor [options]     one JSON line on stdout\n"
    "  settle [--jkr] [--dense] [--threads N] [--particles N] [--steps N] [--seed S] [--kernel K]\n"
    "         [--pair-loop L]\n"
    "      the settle problem of issue 3 (29,791 spheres fall into a box, 20,000 steps), the\n"
    "      one bench/run_settle.sh runs against LIGGGHTS and LAMMPS\n"
    "  aor [--preset quick|paper] [--threads N] [--seed S] [--shapes spheres|mix] [--kernel K]\n"
    "      [--pair-loop L]\n"
    "      one angle-of-repose run of the preset (Table 6 parameters): CPU and wall time, steps,\n"
    "      ns per particle-step and contacts per particle (at the end and averaged over the steps)\n"
    "      for the filling, lifting and settling phases, and the angle\n"
    "  --kernel portable|avx512: the contact kernel (default: avx512 where the CPU has it); both\n"
    "      give the same bits (core/contact/contact_kernels.hpp)\n"
    "  --pair-loop automatic|fused|scan: how the pair loop finds the pairs in reach (default\n"
    "      automatic: scan when the particles outgrow the L2 cache); the same bits (core/world.hpp)\n";

// --kernel and --pair-loop: chosen before the run, the kernel reported in the JSON line
std::string choose_kernel(const Arguments& args) {
  if (const auto k = args.value("kernel")) core::select_contact_kernel(core::contact_kernel_from_name(*k));
  if (const auto l = args.value("pair-loop")) core::select_pair_loop(core::pair_loop_from_name(*l));
  return std::string(core::contact_kernel_name(core::active_contact_kernel()));
}

void no_positionals(const Arguments& args, const std::string& verb) {
  if (!args.positionals().empty())
    throw std::invalid_argument("bench " + verb + ": unexpected argument '" + args.positionals()[0] + "'\n" +
                                kBenchUsage);
}

int bench_settle(const std::vector<std::string>& argv, std::ostream& out) {
  const Arguments args(argv, {"threads", "particles", "steps", "seed", "kernel", "pair-loop"}, {"jkr", "dense"},
                       kBenchUsage);
  no_positionals(args, "settle");
  const std::string kernel = choose_kernel(args);
  core::SettleOptions opt;
  opt.jkr = args.has("jkr");
  opt.dense = args.has("dense");
  opt.threads = static_cast<int>(args.integer("threads", 1, 1, 256));
  opt.particles = static_cast<std::uint64_t>(args.integer("particles", 29791, 1, 50000000));
  opt.steps = static_cast<std::uint64_t>(args.integer("steps", 20000, 1, 100000000));
  opt.seed = static_cast<std::uint64_t>(args.integer("seed", 1, 0, 1L << 62));
  const core::SettleResult r = core::run_settle(opt);
  nlohmann::json j{{"benchmark", "settle"},
                   {"jkr", opt.jkr},
                   {"dense", opt.dense},
                   {"threads", opt.threads},
                   {"kernel", kernel},
                   {"pair_loop", args.value_or("pair-loop", "automatic")},
                   {"particles", r.particles},
                   {"steps", r.steps},
                   {"wall_s", r.wall_s},
                   {"cpu_s", r.cpu_s},
                   {"particle_steps_per_s", r.particle_steps_per_s},
                   {"contacts", r.contacts},
                   {"pair_contacts", r.pair_contacts},
                   {"wall_contacts", r.wall_contacts},
                   {"neighbor_rebuilds", r.neighbor_rebuilds},
                   {"mean_pair_contacts_per_particle", r.mean_pair_contacts_per_particle},
                   {"mean_wall_contacts_per_particle", r.mean_wall_contacts_per_particle},
                   {"ok", r.ok}};
  if (!r.ok) j["error"] = r.error;
  out << j.dump() << '\n';
  return r.ok ? 0 : 3;
}

int bench_aor(const std::vector<std::string>& argv, std::ostream& out) {
  const Arguments args(argv, {"threads", "seed", "preset", "shapes", "kernel", "pair-loop"}, {}, kBenchUsage);
  no_positionals(args, "aor");
  const std::string kernel = choose_kernel(args);
  const std::string preset = args.value_or("preset", "quick");
  const std::string shapes = args.value_or("shapes", "spheres");
  core::AorSpec spec = core::aor_preset(core::preset_from_name(preset), core::shape_mix_from_name(shapes));
  spec.threads = static_cast<int>(args.integer("threads", 1, 1, 256));
  const auto seed = static_cast<std::uint64_t>(args.integer("seed", 1, 0, 1L << 62));
  const core::AorBenchResult b = core::run_aor_bench(spec, core::SoilParameters{}, seed);
  const core::AorResult& r = b.run;
  nlohmann::json phases = nlohmann::json::object();
  std::uint64_t phase_steps = 0;
  double phase_cpu = 0.0;
  for (const core::AorPhaseCost& p : b.phases) {
    phases[p.name] = {{"steps", p.steps},
                      {"cpu_s", p.cpu_s},
                      {"wall_s", p.wall_s},
                      {"ns_per_particle_step", p.ns_per_particle_step(r.sphere_count)},
                      {"contacts_per_particle", p.contacts_per_particle},
                      {"wall_contacts_per_particle", p.wall_contacts_per_particle},
                      {"mean_pair_contacts_per_particle", p.mean_pair_contacts_per_particle},
                      {"mean_wall_contacts_per_particle", p.mean_wall_contacts_per_particle},
                      {"neighbor_rebuilds", p.neighbor_rebuilds}};
    phase_steps += p.steps;
    phase_cpu += p.cpu_s;
  }
  const double ns = phase_steps > 0 && r.sphere_count > 0
                        ? 1e9 * phase_cpu / (static_cast<double>(phase_steps) * static_cast<double>(r.sphere_count))
                        : 0.0;
  nlohmann::json j{{"benchmark", "aor"},
                   {"preset", preset},
                   {"shapes", shapes},
                   {"seed", seed},
                   {"threads", spec.threads},
                   {"kernel", kernel},
                   {"pair_loop", args.value_or("pair-loop", "automatic")},
                   {"ok", r.ok},
                   {"particles", r.sphere_count},
                   {"bodies", r.particles},
                   {"steps", r.steps},
                   {"time_step_s", r.time_step_s},
                   {"cpu_s", b.cpu_s},
                   {"wall_s", b.wall_s},
                   {"ns_per_particle_step", ns},
                   {"phases", phases},
                   {"aor_deg", r.aor_deg},
                   {"aor_sd_deg", r.aor_sd_deg}};
  if (!r.ok) j["error"] = r.error;
  out << j.dump() << '\n';
  return r.ok ? 0 : 3;
}

}  // namespace

int run_bench_command(const std::vector<std::string>& argv, std::ostream& out) {
  help_if_asked(argv, kBenchUsage);
  const std::string which = argv.empty() ? "" : argv[0];
  const std::vector<std::string> rest(argv.begin() + (argv.empty() ? 0 : 1), argv.end());
  if (which == "settle") return bench_settle(rest, out);
  if (which == "aor") return bench_aor(rest, out);
  throw std::invalid_argument(std::string("bench: which benchmark? (available: settle, aor)\n") + kBenchUsage);
}

}  // namespace soilcal::service
