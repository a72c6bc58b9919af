#pragma once
/// A design factor and its coding between natural and coded units (rsm's vocabulary).

#include <string>
#include <vector>

namespace soilcal::doe {

/// One factor of a design. Coded units map `low` to -1 and `high` to +1, linearly in the natural
/// value, or linearly in log10 of it when `log_scale` is set (for stiffnesses spanning decades).
struct Factor {
  std::string name;   ///< short name used in term names ("D", "mu_s")
  double low = -1.0;  ///< natural value at coded -1
  double high = 1.0;  ///< natural value at coded +1
  std::string unit{};  ///< unit of the natural value, for display ("Pa", "J/m^2", "")
  bool log_scale = false;

  /// Throws std::invalid_argument naming the factor if low >= high or a log factor is not > 0.
  void validate() const;
  double to_coded(double natural) const;
  double to_natural(double coded) const;
};

/// Parses "D:0.45:0.75,E:0.15:0.25" (optionally "name:low:high:log") into factors.
/// Throws std::invalid_argument with the offending item on malformed input.
std::vector<Factor> parse_factor_list(const std::string& text);

}  // namespace soilcal::doe
