// The direct shear rig on the quick preset. Measured (3 mm of shear, 0.02 m/s, seed 1):
//   cohesionless (gamma = 0):      tau_peak 28.0 / 57.7 / 94.1 kPa at 50 / 100 / 200 kPa:
//                                  c = 9.8 kPa, phi = 23.3 deg, R^2 = 0.983
//   Table 6 (JKR gamma 0.33 J/m^2, Bond-scaled):
//                                  16.8 / 35.6 / 71.0 kPa: c = -0.9 kPa, phi = 19.8 deg, R^2 = 1.000
// The cohesionless peak envelope is curved (dense, dilatant specimen: the 50 kPa point lies
// above the line), which gives an apparent c; the JKR specimen packs looser and comes out
// weaker, so this rig version does NOT show "JKR raises c" (see the report). What is checked
// here: the strength rises with the normal stress, the friction angle is that of frictional
// spheres, the servo holds the stress, and the quasi-static guard works.
#include <gtest/gtest.h>

#include "core/rigs/presets.hpp"
#include "core/rigs/shear_rig.hpp"

namespace soilcal::core {
namespace {

TEST(ShearRig, FrictionalSpheresStrengthRisesWithNormalStress) {
  ShearSpec spec = shear_preset(Preset::quick);
  spec.shear_displacement_m = 0.002;
  SoilParameters p;
  p.jkr_surface_energy_J_m2 = 0.0;
  const ShearSeriesResult r = run_shear_series(spec, p, {50e3, 150e3}, 1);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.points.size(), 2u);
  const ShearResult& lo = r.points[0];
  const ShearResult& hi = r.points[1];
  EXPECT_TRUE(lo.consolidated);
  EXPECT_TRUE(hi.consolidated);
  EXPECT_NEAR(lo.normal_stress_mean_Pa, 50e3, 5e3);   // the servo holds the normal stress
  EXPECT_NEAR(hi.normal_stress_mean_Pa, 150e3, 15e3);
  EXPECT_GT(hi.peak_shear_Pa, 2.0 * lo.peak_shear_Pa);
  EXPECT_GT(r.peak_fit.friction_angle_deg, 15.0);
  EXPECT_LT(r.peak_fit.friction_angle_deg, 35.0);
  EXPECT_LT(lo.inertial_number, 1e-3);
  EXPECT_TRUE(lo.warnings.empty()) << lo.warnings.front();
  EXPECT_GT(lo.curve.size(), 10u);
  EXPECT_GT(lo.specimen_height_m, 0.015);
  EXPECT_LT(lo.specimen_height_m, 0.03);
}

TEST(ShearRig, QuasiStaticGuard) {
  ShearSpec spec = shear_preset(Preset::quick);
  spec.shear_speed_m_s = 0.5;
  spec.refuse_inertial_number_above = true;
  try {
    run_shear(spec, SoilParameters{}, 50e3, 1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("inertial number"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("shear.shear_speed_m_s"), std::string::npos) << e.what();
  }
  spec = shear_preset(Preset::quick);
  spec.shear_displacement_m = 0.05;
  EXPECT_THROW(run_shear(spec, SoilParameters{}, 50e3, 1), std::invalid_argument);
  EXPECT_THROW(run_shear(shear_preset(Preset::quick), SoilParameters{}, -1.0, 1), std::invalid_argument);
  EXPECT_THROW(run_shear_series(shear_preset(Preset::quick), SoilParameters{}, {50e3}, 1), std::invalid_argument);
}

}  // namespace
}  // namespace soilcal::core
