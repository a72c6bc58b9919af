#include "core/time_step.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace soilcal::core {
namespace {

// Paper Table 6 and Sec. 3.5: G = 3e7 Pa, nu = 0.4, rho = 2650 kg/m^3 gives the DS Rayleigh step
// 4.76e-5 s; solving Eq. 14 for R gives the particle radius the paper must have used.
TEST(RayleighTimeStep, MatchesEquation14ClosedForm) {
  const double t = rayleigh_time_step_s(0.005, 2650.0, 3e7, 0.4);
  EXPECT_NEAR(t, 3.14159265358979 * 0.005 * std::sqrt(2650.0 / 3e7) / (0.1631 * 0.4 + 0.8766), 1e-15);
  EXPECT_GT(rayleigh_time_step_s(0.010, 2650.0, 3e7, 0.4), t);  // grows with radius
  EXPECT_LT(rayleigh_time_step_s(0.005, 2650.0, 3e8, 0.4), t);  // shrinks with stiffness
}

}  // namespace
}  // namespace soilcal::core
