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
#include <cstdlib>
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

namespace soilcal::testing {

// Sends raw bytes on a fresh loopback connection and returns the server's first answer: for
// requests httplib's client will not send (bytes that are not UTF-8, broken request lines,
// half-sent bodies). With `half_close` the client then shuts its side (the server sees EOF).
inline std::string raw_exchange(int port, const std::string& bytes, int timeout_s = 10, bool half_close = false) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = htons(static_cast<uint16_t>(port));
  timeval tv{timeout_s, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  std::string out;
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0) {
    for (std::size_t sent = 0; sent < bytes.size();) {
      const ssize_t n = ::send(fd, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) break;
      sent += static_cast<std::size_t>(n);
    }
    if (half_close) ::shutdown(fd, SHUT_WR);
    char buf[4096];
    for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;) {
      out.append(buf, static_cast<std::size_t>(n));
      const auto head = out.find("\r\n\r\n");  // stop at the end of the first response
      if (head == std::string::npos) continue;
      const auto len = out.find("Content-Length: ");
      const std::size_t body = len == std::string::npos || len > head ? 0 : std::strtoul(out.c_str() + len + 16, nullptr, 10);
      if (out.size() >= head + 4 + body) break;
    }
  }
  ::close(fd);
  return out;
}

// The status code of a raw HTTP response ("HTTP/1.1 404 Not Found..."), 0 if none.
inline int raw_status(const std::string& response) {
  if (response.rfind("HTTP/1.", 0) != 0 || response.size() < 12) return 0;
  return std::atoi(response.c_str() + 9);
}

// The body of the first raw response (after the blank line).
inline std::string raw_body(const std::string& response) {
  const auto at = response.find("\r\n\r\n");
  if (at == std::string::npos) return "";
  const auto len = response.find("Content-Length: ");
  if (len == std::string::npos || len > at) return response.substr(at + 4);
  return response.substr(at + 4, static_cast<std::size_t>(std::atol(response.c_str() + len + 16)));
}

// {"error": {"code": "...", "message": "..."}}: the API's one error shape.
inline bool is_error_shape(const std::string& body) {
  const auto j = nlohmann::json::parse(body, nullptr, false);
  return j.is_object() && j.contains("error") && j["error"].is_object() && j["error"].contains("code") &&
         j["error"]["code"].is_string() && j["error"].contains("message") && j["error"]["message"].is_string();
}

}  // namespace soilcal::testing
