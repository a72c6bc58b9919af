#pragma once
/// Private to the World sources (world*.cpp): the failure helpers.

#include <limits>
#include <stdexcept>
#include <string>

namespace soilcal::core::detail {

/// A scene the World refuses: thrown at build or initialize() time, never while stepping.
[[noreturn]] inline void fail(const std::string& what) { throw std::invalid_argument(what); }

inline constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace soilcal::core::detail
