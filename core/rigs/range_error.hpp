#pragma once
/// The one way rigs report a setting outside its allowed range (validate() at set-up).

#include <sstream>
#include <stdexcept>
#include <string>

namespace soilcal::core {

/// A value with 6 significant digits, for error messages.
inline std::string format_number(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

/// Throws std::invalid_argument "<field> = <v> is outside the allowed range <range>".
[[noreturn]] inline void throw_out_of_range(const std::string& field, double v, const std::string& range) {
  throw std::invalid_argument(field + " = " + format_number(v) + " is outside the allowed range " + range);
}

}  // namespace soilcal::core
