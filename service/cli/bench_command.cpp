#include "service/cli/bench_command.hpp"

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/scenes/settle_scene.hpp"
#include "service/cli/arguments.hpp"

namespace soilcal::service {

int run_bench_command(const std::vector<std::string>& argv, std::ostream& out) {
  const Arguments args(argv, {"threads", "particles", "steps", "seed"}, {"jkr", "dense"});
  if (args.positionals().size() != 1 || args.positionals()[0] != "settle")
    throw std::invalid_argument("bench: which benchmark? (available: settle)");
  core::SettleOptions opt;
  opt.jkr = args.has("jkr");
  opt.dense = args.has("dense");
  opt.threads = static_cast<int>(args.integer("threads", 1, 1, 256));
  opt.particles = static_cast<std::uint64_t>(args.integer("particles", 29791, 1, 50000000));
  opt.steps = static_cast<std::uint64_t>(args.integer("steps", 20000, 1, 100000000));
  opt.seed = static_cast<std::uint64_t>(args.integer("seed", 1, 0, 1L << 62));
  const core::SettleResult r = core::run_settle(opt);
  nlohmann::json j{{"benchmark", "settle"}, {"jkr", opt.jkr}, {"dense", opt.dense}, {"threads", opt.threads},
                   {"particles", r.particles}, {"steps", r.steps}, {"wall_s", r.wall_s},
                   {"cpu_s", r.cpu_s}, {"particle_steps_per_s", r.particle_steps_per_s}, {"contacts", r.contacts},
                   {"pair_contacts", r.pair_contacts}, {"wall_contacts", r.wall_contacts},
                   {"neighbor_rebuilds", r.neighbor_rebuilds}, {"ok", r.ok}};
  if (!r.ok) j["error"] = r.error;
  out << j.dump() << '\n';
  return r.ok ? 0 : 3;
}

}  // namespace soilcal::service
