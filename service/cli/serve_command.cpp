#include "service/cli/serve_command.hpp"

#include <csignal>
#include <filesystem>
#include <memory>
#include <iostream>
#include <thread>

#include "service/cli/arguments.hpp"
#include "service/exec/slurm_executor.hpp"
#include "service/exec/thread_pool_executor.hpp"
#include "service/http/http_server.hpp"
#include "service/pipeline/orchestrator.hpp"

namespace soilcal::service {
namespace {

const char* kUsage =
    "usage: soilcal serve [options]\n"
    "  the REST API, the campaign pipeline, a worker pool and the web page; Ctrl-C stops it\n"
    "  --host 127.0.0.1 --port 8080   where to listen (port 0: any free port)\n"
    "  --db soilcal.sqlite          the campaign database (created if missing)\n"
    "  --workers N                  simulations at once (default: the number of cores)\n"
    "  --token T                    require 'Authorization: Bearer T' for changes\n"
    "  --web DIR                    the page's files (default: the source tree's web/)\n"
    "  --slurm-workdir DIR          run campaigns with execution.executor = \"slurm\" as Slurm\n"
    "                               job arrays in this shared directory (docs/SLURM.md), with\n"
    "    [--slurm-partition P] [--slurm-time HH:MM:SS] [--slurm-cpus N] [--slurm-mem 1G]\n"
    "    [--slurm-parallel K] [--slurm-sbatch-arg ARG]\n"
    "  -h, --help                   this text\n";

HttpServer* g_server = nullptr;
extern "C" void on_signal(int) {
  if (g_server) g_server->stop();
}

}  // namespace

int run_serve_command(const std::vector<std::string>& argv) {
  const Arguments args(argv, {"host", "port", "db", "workers", "token", "web", "slurm-workdir", "slurm-partition",
                              "slurm-time", "slurm-cpus", "slurm-mem", "slurm-parallel", "slurm-sbatch-arg"},
                       {}, kUsage);
  ServerOptions opt;
  opt.host = args.value_or("host", "127.0.0.1");
  opt.port = static_cast<int>(args.integer("port", 8080, 0, 65535));
  opt.token = args.value("token");
  opt.web_dir = args.value_or("web", SOILCAL_WEB_DIR);
  const std::string db = args.value_or("db", "soilcal.sqlite");
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int workers = static_cast<int>(args.integer("workers", hw, 1, 256));

  ThreadPoolExecutor executor(workers);
  std::map<std::string, Executor*> executors{{"local", &executor}};
  // With a shared work directory, campaigns whose spec says execution.executor = "slurm" run
  // their points as Slurm job arrays (docs/SLURM.md).
  std::unique_ptr<SlurmExecutor> slurm;
  if (const auto dir = args.value("slurm-workdir")) {
    SlurmOptions so;
    so.work_dir = *dir;
    so.binary = std::filesystem::canonical("/proc/self/exe").string();
    so.partition = args.value_or("slurm-partition", "");
    so.time_limit = args.value_or("slurm-time", so.time_limit);
    so.cpus_per_task = static_cast<int>(args.integer("slurm-cpus", so.cpus_per_task, 1, 1024));
    so.mem = args.value_or("slurm-mem", so.mem);
    so.max_parallel = static_cast<int>(args.integer("slurm-parallel", so.max_parallel, 0, 100000));
    if (const auto extra = args.value("slurm-sbatch-arg")) so.extra_sbatch_args.push_back(*extra);
    slurm = std::make_unique<SlurmExecutor>(so);
    executors["slurm"] = slurm.get();
  }
  Orchestrator orchestrator(db, executors);
  CampaignApi api(db, [&] { orchestrator.wake(); }, workers);
  HttpServer server(api, opt);
  const int port = server.bind();
  if (port < 0) {
    std::cerr << "soilcal: error: cannot bind " << opt.host << ":" << opt.port << '\n';
    return 1;
  }
  orchestrator.start();
  g_server = &server;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::cout << "soilcal: serving http://" << opt.host << ":" << port << "/ (database " << db << ", " << workers
            << " workers" << (slurm ? ", Slurm work dir " + *args.value("slurm-workdir") : std::string())
            << (opt.token ? ", token required for changes" : "") << ")" << std::endl;
  server.serve_bound();
  g_server = nullptr;
  orchestrator.stop();
  std::cout << "soilcal: stopped" << std::endl;
  return 0;
}

}  // namespace soilcal::service
