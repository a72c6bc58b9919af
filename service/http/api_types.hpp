#pragma once
/// Plain request and response values for the HTTP handlers (no httplib types beyond the server).

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>

namespace soilcal::service {

struct ApiRequest {
  std::string method, path, body;
  std::map<std::string, std::string> path_params, query;
};

struct ApiResponse {
  int status = 200;
  nlohmann::json body = nlohmann::json::object();
  std::map<std::string, std::string> headers;
  /// A body that is not JSON (e.g. text/csv), sent as is with headers["Content-Type"].
  std::optional<std::string> text{};
};

/// Thrown by handlers; the error mapper turns it into {"error": {code, message, field?, details?}}.
struct ApiError : std::runtime_error {
  ApiError(int status, std::string code, const std::string& message, std::optional<std::string> field = std::nullopt,
           nlohmann::json details = nullptr)
      : std::runtime_error(message),
        status(status),
        code(std::move(code)),
        field(std::move(field)),
        details(std::move(details)) {}
  int status;
  std::string code;
  std::optional<std::string> field;
  nlohmann::json details;
};

/// The one error shape of the API.
nlohmann::json error_body(const std::string& code, const std::string& message,
                          const std::optional<std::string>& field = std::nullopt,
                          const nlohmann::json& details = nullptr);

}  // namespace soilcal::service
