#include "service/http/http_server.hpp"

#include <httplib.h>
#include <sys/socket.h>

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <functional>
#include <iostream>
#include <regex>
#include <set>
#include <thread>
#include <vector>

#include "service/http/json_body.hpp"
#include "store/database.hpp"

namespace soilcal::service {
using nlohmann::json;

namespace {

using Handler = ApiResponse (CampaignApi::*)(const ApiRequest&);

struct Route {
  const char* method;
  const char* path;  ///< OpenAPI form, {name} for parameters
  Handler handler;
  const char* summary;
};

// The API. One table: the server registers these routes and the OpenAPI document lists them.
const std::vector<Route>& routes() {
  static const std::vector<Route> r{
      {"GET", "/api/health", &CampaignApi::health, "Service health"},
      {"GET", "/api/defaults", &CampaignApi::defaults,
       "The default campaign spec (the paper's plan); ?preset= gives that preset's"},
      {"POST", "/api/campaigns", &CampaignApi::create_campaign,
       "Submit a campaign (201 + Location; 422 lists {field, problem})"},
      {"GET", "/api/campaigns", &CampaignApi::list_campaigns, "All campaigns with state and progress"},
      {"GET", "/api/campaigns/{id}", &CampaignApi::get_campaign,
       "State, current stage, progress fraction, ETA, events"},
      {"GET", "/api/campaigns/{id}/points", &CampaignApi::get_points, "Every run of every design point"},
      // Before the JSON stage route, whose pattern also matches "pb.csv".
      {"GET", "/api/campaigns/{id}/stages/{stage}.csv", &CampaignApi::get_stage_csv,
       "A stage's runs as CSV (Design-Expert, soilcal doe analyze)"},
      {"GET", "/api/campaigns/{id}/stages/{stage}", &CampaignApi::get_stage,
       "A stage's design, results and analysis (pb, sa, bb, verify, ds, effects, recal, confirm, tillage)"},
      {"GET", "/api/campaigns/{id}/runs/{run}", &CampaignApi::get_run, "One run with its full rig result"},
      {"GET", "/api/campaigns/{id}/parameters", &CampaignApi::get_parameters,
       "The fitted DEM parameter set with provenance"},
      {"GET", "/api/campaigns/{id}/report", &CampaignApi::get_report,
       "Direct shear validation: errors before and after, the effect added and its evidence"},
      {"POST", "/api/campaigns/{id}/measurements", &CampaignApi::post_measurements,
       "Physical test data: AoR replicates, direct shear strengths per normal stress"},
      {"GET", "/api/campaigns/{id}/measurements", &CampaignApi::get_measurements, "The latest measured data per test"},
      {"POST", "/api/campaigns/{id}/tillage", &CampaignApi::post_tillage,
       "Run the subsoiler bin on the calibrated set (202 + Location of the tillage stage; 409 before done)"},
      {"POST", "/api/campaigns/{id}/cancel", &CampaignApi::cancel_campaign,
       "Cancel a queued or running campaign (ends its queued runs)"},
      {"DELETE", "/api/campaigns/{id}", &CampaignApi::delete_campaign, "Delete a campaign and everything it stored"},
  };
  return r;
}
constexpr const char* kOpenApiPath = "/api/openapi.json";

// What web/index.html loads (the page, its script and style, the plotly bundle that
// scripts/vendor_web.sh copies to web/vendor/); nothing else under web/ is served.
const std::set<std::string> kPageFiles{"/", "/index.html", "/app.js", "/style.css", "/vendor/plotly.min.js"};

// "/api/campaigns/{id}/stages/{stage}" -> regex with one group per parameter, and their names.
std::pair<std::string, std::vector<std::string>> to_regex(const std::string& path) {
  static const std::regex param(R"(\{([a-z_]+)\})");
  std::vector<std::string> names;
  for (auto it = std::sregex_iterator(path.begin(), path.end(), param); it != std::sregex_iterator(); ++it)
    names.push_back((*it)[1]);
  static const std::regex dot(R"(\.)");
  return {std::regex_replace(std::regex_replace(path, dot, R"(\.)"), param, "([^/]+)"), names};
}

// The methods the route table has for a path (HEAD with GET); empty if no route matches it.
std::vector<std::string> allowed_methods(const std::string& path) {
  static const auto patterns = [] {
    std::vector<std::pair<std::regex, std::string>> p;
    for (const auto& r : routes()) p.emplace_back(std::regex(to_regex(r.path).first), r.method);
    p.emplace_back(std::regex(kOpenApiPath), "GET");
    return p;
  }();
  std::vector<std::string> methods;
  for (const auto& [pattern, method] : patterns)
    if (std::regex_match(path, pattern) && std::find(methods.begin(), methods.end(), method) == methods.end()) {
      methods.push_back(method);
      if (method == "GET") methods.push_back("HEAD");
    }
  return methods;
}

std::string joined(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : ", ") + i;
  return out;
}

// With the charset parameter httplib does not brotli-compress the body (see the constructor).
constexpr const char* kJson = "application/json; charset=utf-8";

void send(httplib::Response& res, const ApiResponse& r) {
  res.status = r.status;
  for (const auto& [k, v] : r.headers) res.set_header(k, v);
  if (r.text) res.set_content(*r.text, res.get_header_value("Content-Type"));
  else if (r.status != 204) res.set_content(dump_safe(r.body), kJson);
}

void send_error(httplib::Response& res, int status, const std::string& code, const std::string& message) {
  send(res, {status, error_body(code, message), {}});
}

void log_error(const httplib::Request& req, const std::string& what) {
  std::cerr << "soilcal: " << req.method << " " << dump_safe(json(req.path)) << ": " << what << std::endl;
}

// The outermost guard of every handler: an exception becomes a JSON error, never a dead
// process or a 500 that carries the exception text (the text goes to the log).
template <class F>
void guarded(const httplib::Request& req, httplib::Response& res, F&& f) noexcept {
  try {
    try {
      f();
    } catch (const ApiError& e) {
      send(res, {e.status, error_body(e.code, e.what(), e.field, e.details), {}});
    } catch (const store::DatabaseError& e) {
      if (!e.busy()) throw;
      log_error(req, e.what());
      send(res, {503, error_body("busy", "the database is busy: retry shortly"), {{"Retry-After", "1"}}});
    }
  } catch (const std::exception& e) {
    log_error(req, e.what());
    res.headers.clear();
    send_error(res, 500, "internal", "internal error (logged on the server)");
  } catch (...) {
    log_error(req, "unknown exception");
    res.headers.clear();
    res.status = 500;
  }
}

// Reads the body through httplib's reader, which inflates gzip: the limit holds for the
// inflated bytes, not only for what came over the wire.
std::string read_body(const httplib::ContentReader& reader, httplib::Response& res, std::size_t max_bytes) {
  std::string body;
  bool too_big = false;
  const bool ok = reader([&](const char* data, std::size_t n) {
    if (body.size() + n > max_bytes) return !(too_big = true);
    body.append(data, n);
    return true;
  });
  if (too_big || (!ok && res.status == 413))
    throw ApiError(413, "payload_too_large",
                   "the body is larger than the server accepts (" + std::to_string(max_bytes) +
                       " bytes, counted after inflating gzip)");
  if (!ok) throw ApiError(400, "bad_body", "the body could not be read (cut short, or not valid gzip)");
  return body;
}

// Compares without an early exit, so the time taken does not tell how much of a token matched.
bool same_token(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// Refusals made before httplib reads a body: encodings it would inflate without a limit or
// ignore, multipart bodies, paths and methods that are not in the route table or the page.
std::optional<ApiResponse> refuse_early(const httplib::Request& req) {
  const std::string encoding = lower(req.get_header_value("Content-Encoding"));
  if (req.has_header("Content-Encoding") && encoding != "identity" && encoding != "gzip")
    return ApiResponse{415, error_body("unsupported_encoding", "Content-Encoding must be identity or gzip"), {}};
  if (lower(req.get_header_value("Content-Type")).rfind("multipart/", 0) == 0)
    return ApiResponse{400, error_body("bad_json", "the body must be a JSON document, not multipart"), {}};
  const bool api = req.path.rfind("/api/", 0) == 0;
  const std::vector<std::string> allow = api                          ? allowed_methods(req.path)
                                         : kPageFiles.count(req.path) ? std::vector<std::string>{"GET", "HEAD"}
                                                                      : std::vector<std::string>{};
  if (allow.empty()) return ApiResponse{404, error_body("not_found", "no route " + req.method + " " + req.path), {}};
  if (std::find(allow.begin(), allow.end(), req.method) != allow.end()) return std::nullopt;
  return ApiResponse{405,
                     error_body("method_not_allowed",
                                req.method + " is not allowed on " + req.path + " (allowed: " + joined(allow) + ")"),
                     {{"Allow", joined(allow)}}};
}

}  // namespace

json openapi_document() {
  json paths = json::object();
  for (const auto& r : routes()) {
    const bool mutating = std::string(r.method) != "GET";
    json op{{"summary", r.summary},
            {"responses", {{"200", {{"description", "OK"}}}, {"4XX", {{"description", "error"}}}}}};
    json params = json::array();
    for (const auto& name : to_regex(r.path).second)
      params.push_back({{"name", name}, {"in", "path"}, {"required", true}, {"schema", {{"type", "string"}}}});
    if (!params.empty()) op["parameters"] = params;
    // The token guards what changes state (when the server has one: --token).
    if (mutating) op["security"] = json::array({json{{"bearer", json::array()}}});
    std::string method = r.method;
    std::transform(method.begin(), method.end(), method.begin(), ::tolower);
    paths[r.path][method] = op;
  }
  paths[kOpenApiPath]["get"] = {{"summary", "This document"}, {"responses", {{"200", {{"description", "OK"}}}}}};
  // What a seed fixes (docs/REPRODUCIBILITY.md); the other fields: GET /api/defaults.
  paths["/api/campaigns"]["post"]["requestBody"] = {
      {"required", true},
      {"content",
       {{"application/json",
         {{"schema",
           {{"type", "object"},
            {"description", "A campaign spec; {} takes every default (GET /api/defaults lists them)"},
            {"properties",
             {{"seed",
               {{"type", "integer"},
                {"minimum", 0},
                {"description",
                 "Master seed of every run of the campaign. The same spec and seed give the same campaign bit for bit "
                 "on any x86-64 machine with AVX2 and FMA running a binary of the same commit, compiler and libraries "
                 "(built for -march=x86-64-v3, the default); across other builds, compilers or library versions "
                 "only statistically. Each run records its provenance (commit, compiler, ISA, CPU, threads, "
                 "attempt)."}}},
              {"preset",
               {{"type", "string"},
                {"enum", {"quick", "standard", "paper"}},
                {"description",
                 "standard (default): 3 mm particles, surface energy ~ R, the heap read by its envelope "
                 "(docs/RESOLUTION.md); quick: a smoke test, not a calibration (seed sd 2-7 deg); paper: 1.5 mm "
                 "particles"}}},
              {"rolling",
               {{"type", "string"},
                {"enum", {"epsd", "type_a"}},
                {"description",
                 "Rolling resistance: epsd (default; the presets were measured with it) or type_a (EDEM's constant "
                 "directional torque, the paper's model; it holds heaps at rest and gives steeper heaps, "
                 "docs/RESOLUTION.md)"}}}}}}}}}}}};
  const auto numbers = [](const char* description) {
    return json{{"type", "array"}, {"items", {{"type", "number"}}}, {"description", description}};
  };
  paths["/api/campaigns/{id}/tillage"]["post"]["requestBody"] = {
      {"required", true},
      {"content",
       {{"application/json",
         {{"schema",
           {{"type", "object"},
            {"description",
             "The subsoiler bin on the campaign's calibrated set: every depth x speed with `replicates` seeds "
             "(at most 48 runs); {} is one pull at 0.03 m and 0.5 m/s with 2 seeds"},
            {"properties",
             {{"depths_m", numbers("working depths below the settled surface")},
              {"speeds_m_s", numbers("travel speeds")},
              {"replicates", {{"type", "integer"}, {"minimum", 1}, {"maximum", 10}}},
              {"preset",
               {{"type", "string"},
                {"enum", {"quick", "standard", "paper"}},
                {"description", "default: the campaign's (its coarse graining)"}}},
              {"tool_stl",
               {{"type", "string"},
                {"description",
                 "ASCII STL of the tool, tip at z = 0, leading face at x = 0, travelling +x; default: the "
                 "built-in subsoiler"}}},
              {"tool_scale",
               {{"type", "number"}, {"description", "file units to metres (0.001 for millimetres)"}}}}}}}}}}}};
  return {{"openapi", "3.0.3"},
          {"info",
           {{"title", "soilcal"},
            {"version", "0.1.0"},
            {"description", "Calibration campaigns for DEM soil models (PB -> SA -> BB -> solve -> verify)"}}},
          {"components", {{"securitySchemes", {{"bearer", {{"type", "http"}, {"scheme", "bearer"}}}}}}},
          {"paths", paths}};
}

namespace {

// Connections are served by threads started on demand, up to a maximum, which then stay for
// the next connections. Each idle or slow client holds one thread until its keep-alive or read
// timeout, so hundreds of them cannot starve a health check (httplib's own pool has 8).
class ConnectionThreads final : public httplib::TaskQueue {
 public:
  explicit ConnectionThreads(std::size_t max_threads) : max_threads_(std::max<std::size_t>(1, max_threads)) {}
  ~ConnectionThreads() override { shutdown(); }

  void enqueue(std::function<void()> fn) override {
    {
      std::lock_guard lock(mutex_);
      jobs_.push_back(std::move(fn));
      if (jobs_.size() > idle_ && threads_.size() < max_threads_) threads_.emplace_back([this] { work(); });
    }
    wake_.notify_one();
  }

  void shutdown() override {
    {
      std::lock_guard lock(mutex_);
      if (stopping_) return;
      stopping_ = true;
    }
    wake_.notify_all();
    for (auto& t : threads_) t.join();
  }

 private:
  void work() {
    for (;;) {
      std::function<void()> job;
      {
        std::unique_lock lock(mutex_);
        ++idle_;
        wake_.wait(lock, [&] { return stopping_ || !jobs_.empty(); });
        --idle_;
        if (jobs_.empty()) return;  // stopping, and nothing left to serve
        job = std::move(jobs_.front());
        jobs_.pop_front();
      }
      try {
        job();  // httplib's connection loop; the handlers inside are guarded already
      } catch (const std::exception& e) {
        std::cerr << "soilcal: connection: " << e.what() << std::endl;
      } catch (...) {
        std::cerr << "soilcal: connection: unknown exception" << std::endl;
      }
    }
  }

  const std::size_t max_threads_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> jobs_;
  std::size_t idle_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace

struct HttpServer::Impl {
  CampaignApi& api;
  ServerOptions options;
  httplib::Server server;
  int listen_fd = -1;  // seen in the socket options, to set the backlog after httplib's listen

  // Runs a route's handler: the token, the path parameters, the body (read here, bounded).
  void handle(const Route& route, const std::vector<std::string>& names, const httplib::Request& req,
              httplib::Response& res, const httplib::ContentReader* reader) {
    guarded(req, res, [&] {
      if (std::string(route.method) != "GET" && options.token &&
          !same_token(req.get_header_value("Authorization"), "Bearer " + *options.token))
        throw ApiError(401, "unauthorized", "this request needs 'Authorization: Bearer <token>'");
      ApiRequest r{req.method, req.path, reader ? read_body(*reader, res, options.max_body_bytes) : req.body, {}, {}};
      for (std::size_t i = 0; i < names.size(); ++i) r.path_params[names[i]] = req.matches[static_cast<int>(i + 1)];
      for (const auto& [k, v] : req.params) r.query[k] = v;
      send(res, (api.*route.handler)(r));
    });
  }
  void register_routes();
  void register_hooks();
};

void HttpServer::Impl::register_routes() {
  for (const auto& route : routes()) {
    const auto [pattern, names] = to_regex(route.path);
    const std::string m = route.method;
    if (m == "GET") {
      server.Get(pattern, [this, &route, names = names](const httplib::Request& req, httplib::Response& res) {
        handle(route, names, req, res, nullptr);
      });
      continue;
    }
    // Routes with a body read it through a content reader: httplib would otherwise inflate a
    // gzip body into memory with no limit before any handler sees it.
    auto with_body = [this, &route, names = names](const httplib::Request& req, httplib::Response& res,
                                                   const httplib::ContentReader& reader) {
      handle(route, names, req, res, &reader);
    };
    if (m == "POST") server.Post(pattern, with_body);
    else if (m == "DELETE") server.Delete(pattern, with_body);
  }
  server.Get(kOpenApiPath, [](const httplib::Request& req, httplib::Response& res) {
    guarded(req, res, [&] { res.set_content(dump_safe(openapi_document(), 2), kJson); });
  });
  if (!options.web_dir.empty()) server.set_mount_point("/", options.web_dir);
}

void HttpServer::Impl::register_hooks() {
  server.set_pre_routing_handler([](const httplib::Request& req, httplib::Response& res) {
    bool refused = false;
    guarded(req, res, [&] {
      if (const auto r = refuse_early(req)) {
        send(res, *r);
        // The body was not read: what follows on this connection is not the next request.
        if (req.has_header("Content-Length") || req.has_header("Transfer-Encoding"))
          res.set_header("Connection", "close");
        refused = true;
      }
    });
    return refused || res.status >= 500 ? httplib::Server::HandlerResponse::Handled
                                        : httplib::Server::HandlerResponse::Unhandled;
  });
  // Anything that still escapes (from inside httplib): a JSON 500 without the exception text
  // (httplib would put it in an EXCEPTION_WHAT header).
  server.set_exception_handler([](const httplib::Request& req, httplib::Response& res, std::exception_ptr ep) {
    guarded(req, res, [&] { std::rethrow_exception(ep); });
  });
  // Errors httplib produces itself (400 for a malformed request, 413, 414, ...) get the JSON shape.
  server.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    guarded(req, res, [&] {
      const std::string code = res.status == 404 ? "not_found" : res.status == 413 ? "payload_too_large" : "http_error";
      const std::string msg = res.status == 404   ? "no route " + req.method + " " + req.path
                              : res.status == 413 ? "the body is larger than the server accepts"
                                                  : "HTTP error " + std::to_string(res.status);
      res.set_content(dump_safe(error_body(code, msg)), kJson);
    });
  });
}

HttpServer::HttpServer(CampaignApi& api, ServerOptions options) : impl_(new Impl{api, std::move(options), {}}) {
  auto& s = impl_->server;
  auto& o = impl_->options;
  s.set_payload_max_length(o.max_body_bytes);
  s.set_keep_alive_timeout(o.keep_alive_timeout_s);
  s.set_read_timeout(o.read_timeout_s, 0);
  s.set_write_timeout(o.read_timeout_s, 0);
  const std::size_t threads = o.max_connection_threads;
  s.new_task_queue = [threads] { return new ConnectionThreads(threads); };
  // httplib listens with a backlog of 5: a burst of connections would wait for SYN retries
  // (1 s, 3 s, ...). The backlog is raised after its listen (bind below). SO_REUSEADDR for a
  // quick restart; not httplib's SO_REUSEPORT, which lets another process share the port.
  s.set_socket_options([this](int fd) {
    const int yes = 1;
    ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    impl_->listen_fd = fd;
  });
  // Headers and body go out in two writes: without TCP_NODELAY (inherited by accepted sockets)
  // Nagle holds the body for the client's delayed ACK, 40 ms on Linux, on every keep-alive answer.
  s.set_tcp_nodelay(true);
  impl_->register_routes();
  impl_->register_hooks();
  // Debian's cpp-httplib answers "Accept-Encoding: br" with brotli at quality 11 for the MIME
  // types it deems compressible, which takes ~20 s for the 4.8 MB plotly bundle on this machine.
  // Scripts and API JSON are sent with equivalent types it leaves alone (see kJson).
  s.set_file_extension_and_mimetype_mapping("js", "application/x-javascript");
}

HttpServer::~HttpServer() { stop(); }

bool HttpServer::listen() { return impl_->server.listen(impl_->options.host, impl_->options.port); }

int HttpServer::bind() {
  const int port = impl_->options.port == 0 ? impl_->server.bind_to_any_port(impl_->options.host)
                   : impl_->server.bind_to_port(impl_->options.host, impl_->options.port) ? impl_->options.port
                                                                                          : -1;
  if (port > 0 && impl_->listen_fd >= 0) ::listen(impl_->listen_fd, SOMAXCONN);
  return port;
}

bool HttpServer::serve_bound() { return impl_->server.listen_after_bind(); }

void HttpServer::stop() { impl_->server.stop(); }

}  // namespace soilcal::service
