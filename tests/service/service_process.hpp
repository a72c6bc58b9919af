#pragma once
// The real `soilcal serve` as a child process, for tests that drive the service over HTTP.
#include <httplib.h>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <thread>

namespace soilcal::testing {

// A free loopback port: bind a plain socket to port 0, read the port, close it. (An httplib
// server bound and then stopped keeps its socket listening, with SO_REUSEPORT, and the kernel
// then hands some connections to that socket, which nobody accepts.)
inline int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  socklen_t len = sizeof addr;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0)
    throw std::runtime_error("no free port");
  ::close(fd);
  return ntohs(addr.sin_port);
}

inline pid_t start_server(const std::string& db, int port, int workers = 2) {
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string p = std::to_string(port), w = std::to_string(workers);
    execl(SOILCAL_BINARY, SOILCAL_BINARY, "serve", "--port", p.c_str(), "--db", db.c_str(), "--workers", w.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

inline void stop_server(pid_t pid) {
  ::kill(pid, SIGTERM);
  waitpid(pid, nullptr, 0);
}

// GET with retries while the server starts.
inline nlohmann::json get(httplib::Client& c, const std::string& path) {
  using namespace std::chrono_literals;
  for (int i = 0; i < 200; ++i) {
    if (auto r = c.Get(path.c_str()); r && r->status == 200) return nlohmann::json::parse(r->body);
    std::this_thread::sleep_for(50ms);
  }
  throw std::runtime_error("GET " + path + " failed");
}

}  // namespace soilcal::testing
