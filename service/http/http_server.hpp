#pragma once
/// The HTTP server: the route table, the error mapper, static files of the page. The only file
/// that includes httplib.h.

#include <memory>
#include <optional>
#include <string>

#include "service/http/campaign_api.hpp"

namespace soilcal::service {

struct ServerOptions {
  std::string host = "127.0.0.1";
  int port = 8080;
  std::optional<std::string> token;  ///< bearer token required for POST/DELETE when set
  std::string web_dir;               ///< static files served at /
  std::size_t max_body_bytes = 256 * 1024;  ///< on the wire and after gzip inflation
  /// Threads serving connections, started on demand: an idle or slow client holds one until its
  /// keep-alive or read timeout, so this many can wait without starving the others.
  std::size_t max_connection_threads = 512;
  int keep_alive_timeout_s = 2;  ///< an idle keep-alive connection is closed after this
  int read_timeout_s = 5;        ///< a client that sends nothing for this long is dropped
};

class HttpServer {
 public:
  HttpServer(CampaignApi& api, ServerOptions options);
  ~HttpServer();
  /// Binds and serves until stop(); returns false if the address could not be bound.
  bool listen();
  /// Binds to the port (0 = any free one) and returns it, without serving yet.
  int bind();
  bool serve_bound();
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The OpenAPI 3 document, generated from the same route table the server registers.
nlohmann::json openapi_document();

}  // namespace soilcal::service
