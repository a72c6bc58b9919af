#include "service/http/http_server.hpp"

#include <httplib.h>

#include <functional>
#include <regex>
#include <vector>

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
      {"GET",    "/api/health",                              &CampaignApi::health,          "Service health"},
      {"GET",    "/api/defaults",                            &CampaignApi::defaults,        "The default campaign spec (the paper's plan)"},
      {"POST",   "/api/campaigns",                           &CampaignApi::create_campaign, "Submit a campaign (201 + Location; 422 lists {field, problem})"},
      {"GET",    "/api/campaigns",                           &CampaignApi::list_campaigns,  "All campaigns with state and progress"},
      {"GET",    "/api/campaigns/{id}",                      &CampaignApi::get_campaign,    "State, current stage, progress fraction, ETA, events"},
      {"GET",    "/api/campaigns/{id}/points",               &CampaignApi::get_points,      "Every run of every design point"},
      {"GET",    "/api/campaigns/{id}/stages/{stage}",       &CampaignApi::get_stage,       "A stage's design, results and analysis (pb, sa, bb, verify, ds, effects, recal, confirm)"},
      {"GET",    "/api/campaigns/{id}/runs/{run}",           &CampaignApi::get_run,         "One run with its full rig result"},
      {"GET",    "/api/campaigns/{id}/parameters",           &CampaignApi::get_parameters,  "The fitted DEM parameter set with provenance"},
      {"GET",    "/api/campaigns/{id}/report",               &CampaignApi::get_report,      "Direct shear validation: errors before and after, the effect added and its evidence"},
      {"POST",   "/api/campaigns/{id}/measurements",         &CampaignApi::post_measurements, "Physical test data: AoR replicates, direct shear strengths per normal stress"},
      {"GET",    "/api/campaigns/{id}/measurements",         &CampaignApi::get_measurements, "The latest measured data per test"},
      {"POST",   "/api/campaigns/{id}/cancel",               &CampaignApi::cancel_campaign, "Cancel a queued or running campaign"},
      {"DELETE", "/api/campaigns/{id}",                      &CampaignApi::delete_campaign, "Delete a campaign and everything it stored"},
  };
  return r;
}

// "/api/campaigns/{id}/stages/{stage}" -> regex with one group per parameter, and their names.
std::pair<std::string, std::vector<std::string>> to_regex(const std::string& path) {
  static const std::regex param(R"(\{([a-z_]+)\})");
  std::vector<std::string> names;
  for (auto it = std::sregex_iterator(path.begin(), path.end(), param); it != std::sregex_iterator(); ++it)
    names.push_back((*it)[1]);
  return {std::regex_replace(path, param, "([^/]+)"), names};
}

// With the charset parameter httplib does not brotli-compress the body (see the constructor).
constexpr const char* kJson = "application/json; charset=utf-8";

void send(httplib::Response& res, const ApiResponse& r) {
  res.status = r.status;
  for (const auto& [k, v] : r.headers) res.set_header(k, v);
  if (r.status != 204) res.set_content(r.body.dump(), kJson);
}

}  // namespace

json openapi_document() {
  json paths = json::object();
  for (const auto& r : routes()) {
    json op{{"summary", r.summary}, {"responses", {{"200", {{"description", "OK"}}}, {"4XX", {{"description", "error"}}}}}};
    json params = json::array();
    for (const auto& name : to_regex(r.path).second)
      params.push_back({{"name", name}, {"in", "path"}, {"required", true}, {"schema", {{"type", "string"}}}});
    if (!params.empty()) op["parameters"] = params;
    std::string method = r.method;
    std::transform(method.begin(), method.end(), method.begin(), ::tolower);
    paths[r.path][method] = op;
  }
  paths["/api/openapi.json"]["get"] = {{"summary", "This document"}, {"responses", {{"200", {{"description", "OK"}}}}}};
  return {{"openapi", "3.0.3"},
          {"info", {{"title", "soilcal"}, {"version", "0.1.0"},
                    {"description", "Calibration campaigns for DEM soil models (PB -> SA -> BB -> solve -> verify)"}}},
          {"components", {{"securitySchemes", {{"bearer", {{"type", "http"}, {"scheme", "bearer"}}}}}}},
          {"paths", paths}};
}

struct HttpServer::Impl {
  CampaignApi& api;
  ServerOptions options;
  httplib::Server server;
};

HttpServer::HttpServer(CampaignApi& api, ServerOptions options) : impl_(new Impl{api, std::move(options), {}}) {
  auto& s = impl_->server;
  auto& o = impl_->options;
  s.set_payload_max_length(o.max_body_bytes);
  for (const auto& route : routes()) {
    const auto [pattern, names] = to_regex(route.path);
    const bool mutating = std::string(route.method) != "GET";
    auto handler = [this, route, names = names, mutating](const httplib::Request& req, httplib::Response& res) {
      try {
        if (mutating && impl_->options.token &&
            req.get_header_value("Authorization") != "Bearer " + *impl_->options.token)
          throw ApiError(401, "unauthorized", "this request needs 'Authorization: Bearer <token>'");
        ApiRequest r{req.method, req.path, req.body, {}, {}};
        for (std::size_t i = 0; i < names.size(); ++i) r.path_params[names[i]] = req.matches[static_cast<int>(i + 1)];
        for (const auto& [k, v] : req.params) r.query[k] = v;
        send(res, (impl_->api.*route.handler)(r));
      } catch (const ApiError& e) {
        send(res, {e.status, error_body(e.code, e.what(), e.field, e.details), {}});
      } catch (const std::exception& e) {
        send(res, {500, error_body("internal", e.what()), {}});
      }
    };
    const std::string m = route.method;
    if (m == "GET") s.Get(pattern, handler);
    else if (m == "POST") s.Post(pattern, handler);
    else if (m == "DELETE") s.Delete(pattern, handler);
  }
  s.Get("/api/openapi.json", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(openapi_document().dump(2), kJson);
  });
  if (!o.web_dir.empty()) s.set_mount_point("/", o.web_dir);
  // Debian's cpp-httplib answers "Accept-Encoding: br" with brotli at quality 11 for the MIME
  // types it deems compressible, which takes ~20 s for the 4.8 MB plotly bundle on this machine.
  // Scripts and API JSON are sent with equivalent types it leaves alone (see kJson).
  s.set_file_extension_and_mimetype_mapping("js", "application/x-javascript");
  // Errors httplib produces itself (unknown route, 413 body too large, ...) get the JSON shape.
  s.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    const std::string code = res.status == 404 ? "not_found" : res.status == 413 ? "payload_too_large" : "http_error";
    const std::string msg = res.status == 404 ? "no route " + req.method + " " + req.path
                            : res.status == 413 ? "the body is larger than the server accepts"
                                                : "HTTP error " + std::to_string(res.status);
    res.set_content(error_body(code, msg).dump(), kJson);
  });
}

HttpServer::~HttpServer() { stop(); }

bool HttpServer::listen() { return impl_->server.listen(impl_->options.host, impl_->options.port); }

int HttpServer::bind() {
  if (impl_->options.port == 0) return impl_->server.bind_to_any_port(impl_->options.host);
  return impl_->server.bind_to_port(impl_->options.host, impl_->options.port) ? impl_->options.port : -1;
}

bool HttpServer::serve_bound() { return impl_->server.listen_after_bind(); }

void HttpServer::stop() { impl_->server.stop(); }

}  // namespace soilcal::service
