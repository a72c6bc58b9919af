#include "core/contact/bond.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "core/range_error.hpp"

namespace soilcal::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void check(bool ok, const char* field, double value, const Interval& range) {
  if (!ok) throw_out_of_range("bond." + std::string(field), value, range);
}

bool positive_finite(double v) { return v > 0.0 && std::isfinite(v); }

}  // namespace

void validate(const BondProperties& b) {
  check(positive_finite(b.normal_stiffness_N_m3), "normal_stiffness_N_m3", b.normal_stiffness_N_m3,
        {'(', 0, kInf, ')'});
  check(positive_finite(b.shear_stiffness_N_m3), "shear_stiffness_N_m3", b.shear_stiffness_N_m3, {'(', 0, kInf, ')'});
  // +inf is allowed: a bond that never breaks in that mode
  check(b.critical_normal_stress_Pa > 0.0, "critical_normal_stress_Pa", b.critical_normal_stress_Pa,
        {'(', 0, kInf, ']'});
  check(b.critical_shear_stress_Pa > 0.0, "critical_shear_stress_Pa", b.critical_shear_stress_Pa, {'(', 0, kInf, ']'});
  check(positive_finite(b.disk_radius_m), "disk_radius_m", b.disk_radius_m, {'(', 0, kInf, ')'});
}

}  // namespace soilcal::core
