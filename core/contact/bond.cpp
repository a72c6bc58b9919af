#include "core/contact/bond.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace soilcal::core {
namespace {

void check(bool ok, const char* field, double value, const char* range) {
  if (ok) return;
  std::ostringstream s;
  s.precision(6);
  s << "bond." << field << " = " << value << " is outside the allowed range " << range;
  throw std::invalid_argument(s.str());
}

bool positive_finite(double v) { return v > 0.0 && std::isfinite(v); }

}  // namespace

void validate(const BondProperties& b) {
  check(positive_finite(b.normal_stiffness_N_m3), "normal_stiffness_N_m3", b.normal_stiffness_N_m3, "(0, inf)");
  check(positive_finite(b.shear_stiffness_N_m3), "shear_stiffness_N_m3", b.shear_stiffness_N_m3, "(0, inf)");
  // +inf is allowed: a bond that never breaks in that mode
  check(b.critical_normal_stress_Pa > 0.0, "critical_normal_stress_Pa", b.critical_normal_stress_Pa, "(0, inf]");
  check(b.critical_shear_stress_Pa > 0.0, "critical_shear_stress_Pa", b.critical_shear_stress_Pa, "(0, inf]");
  check(positive_finite(b.disk_radius_m), "disk_radius_m", b.disk_radius_m, "(0, inf)");
}

}  // namespace soilcal::core
