#pragma once
/// The one way the engine, the rigs and the service report a value outside its allowed range:
///   "<field> = <value> is outside the allowed range [lo, hi)"
/// Numbers print as printf's %.6g (0.0001, 1e+09, inf; never "0.000000"), integers exactly.

#include <cmath>
#include <concepts>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>

namespace soilcal::core {

/// A number for a message: %.6g, with inf, -inf and nan spelled the same on every platform.
inline std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

/// Integers (counts, ids, thread numbers) exactly.
inline std::string format_number(std::integral auto v) { return std::to_string(v); }

/// An interval with its bracket kind on each side, chosen by the caller: '[' or '(' on the left,
/// ']' or ')' on the right; {'{', 0, 1, '}'} is the two-value set of a switch.
struct Interval {
  char left;
  double lo;
  double hi;
  char right;
};

/// "[lo, hi)" with the numbers as format_number prints them.
inline std::string interval_text(const Interval& r) {
  return r.left + format_number(r.lo) + ", " + format_number(r.hi) + r.right;
}

/// "<field> = <value> is outside the allowed range <range>", where range is a text such as
/// "(0, cylinder_height_m)" for a bound that depends on another setting.
inline std::string out_of_range_message(std::string_view field, const auto& value, std::string_view range) {
  return std::string(field) + " = " + format_number(value) + " is outside the allowed range " + std::string(range);
}

/// The same with a numeric interval: out_of_range_message("settle.steps", 0, {'[', 1, inf, ')'}).
inline std::string out_of_range_message(std::string_view field, const auto& value, const Interval& allowed) {
  return out_of_range_message(field, value, interval_text(allowed));
}

/// Throws std::invalid_argument with out_of_range_message(field, value, range).
[[noreturn]] inline void throw_out_of_range(std::string_view field, const auto& value, std::string_view range) {
  throw std::invalid_argument(out_of_range_message(field, value, range));
}

[[noreturn]] inline void throw_out_of_range(std::string_view field, const auto& value, const Interval& allowed) {
  throw std::invalid_argument(out_of_range_message(field, value, allowed));
}

}  // namespace soilcal::core
