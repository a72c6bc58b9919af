#pragma once
/// Reading stored analysis JSON back.

#include <limits>
#include <nlohmann/json.hpp>

namespace soilcal::service {

/// A number the store may hold as null (NaN and infinities are written as null).
inline double number_at(const nlohmann::json& j, const char* key) {
  const nlohmann::json& v = j.at(key);
  return v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>();
}

}  // namespace soilcal::service
