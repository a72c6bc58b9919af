#include "service/cli/serve_command.hpp"

#include <csignal>
#include <iostream>
#include <thread>

#include "service/cli/arguments.hpp"
#include "service/exec/thread_pool_executor.hpp"
#include "service/http/http_server.hpp"
#include "service/pipeline/orchestrator.hpp"

namespace soilcal::service {
namespace {

HttpServer* g_server = nullptr;
extern "C" void on_signal(int) {
  if (g_server) g_server->stop();
}

}  // namespace

int run_serve_command(const std::vector<std::string>& argv) {
  const Arguments args(argv, {"host", "port", "db", "workers", "token", "web"}, {});
  ServerOptions opt;
  opt.host = args.value_or("host", "127.0.0.1");
  opt.port = static_cast<int>(args.integer("port", 8080, 0, 65535));
  opt.token = args.value("token");
  opt.web_dir = args.value_or("web", SOILCAL_WEB_DIR);
  const std::string db = args.value_or("db", "soilcal.sqlite");
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int workers = static_cast<int>(args.integer("workers", hw, 1, 256));

  ThreadPoolExecutor executor(workers);
  Orchestrator orchestrator(db, executor);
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
            << " workers" << (opt.token ? ", token required for changes" : "") << ")" << std::endl;
  server.serve_bound();
  g_server = nullptr;
  orchestrator.stop();
  std::cout << "soilcal: stopped" << std::endl;
  return 0;
}

}  // namespace soilcal::service
