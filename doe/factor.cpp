#include "doe/factor.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace soilcal::doe {

void Factor::validate() const {
  if (name.empty()) throw std::invalid_argument("factor name must not be empty");
  if (!std::isfinite(low) || !std::isfinite(high) || !(low < high))
    throw std::invalid_argument("factor '" + name + "': low must be < high (got low=" +
                                std::to_string(low) + ", high=" + std::to_string(high) + ")");
  if (log_scale && low <= 0.0)
    throw std::invalid_argument("factor '" + name + "': a log-scale factor needs low > 0");
}

double Factor::to_coded(double natural) const {
  if (log_scale) {
    const double l = std::log10(low), h = std::log10(high);
    return (2.0 * std::log10(natural) - (l + h)) / (h - l);
  }
  return (2.0 * natural - (low + high)) / (high - low);
}

double Factor::to_natural(double coded) const {
  if (log_scale) {
    const double l = std::log10(low), h = std::log10(high);
    return std::pow(10.0, 0.5 * (l + h) + 0.5 * coded * (h - l));
  }
  return 0.5 * (low + high) + 0.5 * coded * (high - low);
}

std::vector<Factor> parse_factor_list(const std::string& text) {
  std::vector<Factor> factors;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    std::vector<std::string> parts;
    std::stringstream fields(item);
    std::string field;
    while (std::getline(fields, field, ':')) parts.push_back(field);
    if (parts.size() != 3 && !(parts.size() == 4 && parts[3] == "log"))
      throw std::invalid_argument("factor '" + item + "': expected name:low:high[:log]");
    Factor f;
    f.name = parts[0];
    try {
      std::size_t used = 0;
      f.low = std::stod(parts[1], &used);
      if (used != parts[1].size()) throw std::invalid_argument("trailing");
      f.high = std::stod(parts[2], &used);
      if (used != parts[2].size()) throw std::invalid_argument("trailing");
    } catch (const std::logic_error&) {
      throw std::invalid_argument("factor '" + item + "': low and high must be numbers");
    }
    f.log_scale = parts.size() == 4;
    f.validate();
    factors.push_back(f);
  }
  if (factors.empty()) throw std::invalid_argument("factor list is empty");
  return factors;
}

}  // namespace soilcal::doe
