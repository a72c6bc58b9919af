#pragma once
/// The one parser of request bodies: exactly one JSON document, and a 400 naming the field for
/// what nlohmann's default parser accepts or throws untyped: duplicate keys (last would win),
/// numbers outside the range of a double (1e400), bytes that are not UTF-8, nesting deeper than
/// 32 levels.

#include <nlohmann/json.hpp>
#include <string>

namespace soilcal::service {

/// Throws ApiError 400 (bad_json, empty_body) with the field's path ("factors[1].low").
nlohmann::json parse_json_body(const std::string& body);

/// JSON text for a response: bytes that are not UTF-8 (from a path, say) become U+FFFD instead
/// of an exception.
std::string dump_safe(const nlohmann::json& j, int indent = -1);

}  // namespace soilcal::service
