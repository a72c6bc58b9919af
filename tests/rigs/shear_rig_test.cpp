// The direct shear rig on the quick preset (6 mm of shear at 0.02 m/s, issue 4's checks).
// Measured (peak strength in kPa at 50 / 100 / 200 / 300 kPa; fits on the peaks):
//   Table 6, seed 1:  23.9 / 47.8 / 94.4 / 133.5   c =  3.4 kPa, phi = 23.7 deg (R^2 0.998)
//   Table 6, seed 2:  24.6 / 47.3 / 95.9 / 131.8   c =  4.4 kPa, phi = 23.5 deg (previous
//                     consolidation speeds; seed 1 then 23.7 / 51.7 / 89.7 / 153.0, c = -2.0, 26.6 deg)
//   gamma = 0, 100 / 300 kPa: seed 1 70.3 / 163.7 (c = 23.6 kPa), seed 2 74.6 / 189.8 (c = 17.0)
//   gamma = 20 J/m^2, seed 1:  52.8 / 129.9   c = 14.2 kPa, phi = 21.1 deg (one seed: see below)
// Seed scatter is large (up to 21 kPa at 300 kPa: ~900 spheres, a 5-diameter specimen).
// Cohesionless spheres do NOT give c ~ 0 here: without adhesion the fill packs densely and the
// peak envelope of a dense, dilatant specimen is curved (apparent c = 9-14 % of tau at 300 kPa).
// JKR cohesion: pull-off 3 pi gamma R* per contact over d^2 is, with gamma = 20 J/m^2 x (2/1.5)^2
// (Bond scaling) and R* = 1 mm, d = 4 mm: 0.34 N / 16 mm^2 = 21 kPa, an upper bound; the rise
// measured is a few kPa (below), because any adhesion also loosens the fill, which costs
// friction: JKR specimens lie below the cohesionless ones, and "JKR raises the strength" holds
// against the weakly adhesive Table 6 specimen at low normal stress, not against gamma = 0.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/rigs/presets.hpp"
#include "core/rigs/shear_rig.hpp"
#include "doe/shear_envelope.hpp"

namespace soilcal::core {
namespace {

ShearSeriesResult quick_series(const SoilParameters& p, std::uint64_t seed) {
  return run_shear_series(shear_preset(Preset::quick), p, {100e3, 300e3}, seed);
}

// The peak envelope by the one Mohr-Coulomb fit (doe::fit_envelope), cohesion in Pa.
struct PeakEnvelope {
  double cohesion_Pa = 0, friction_angle_deg = 0;
};
PeakEnvelope peak_fit(const ShearSeriesResult& r) {
  std::vector<doe::StrengthObservation> obs;
  for (const auto& p : r.points) obs.push_back({p.normal_stress_target_Pa / 1e3, p.peak_shear_Pa / 1e3});
  const doe::MohrCoulombEstimate m = doe::fit_envelope(obs);
  return {m.cohesion_kPa * 1e3, m.friction_angle_deg};
}

// Cohesionless frictional spheres: tau rises with sigma, the apparent cohesion stays below 20 %
// of tau(300 kPa) (measured 14 % / 9 %, the curvature of a dense envelope), over 2 seeds.
TEST(ShearRig, CohesionlessSpheresStrengthRisesWithNormalStress) {
  SoilParameters p;
  p.jkr_surface_energy_J_m2 = 0.0;
  for (const std::uint64_t seed : {1u, 2u}) {
    const ShearSeriesResult r = quick_series(p, seed);
    ASSERT_TRUE(r.ok) << r.error;
    const ShearResult& lo = r.points[0];
    const ShearResult& hi = r.points[1];
    EXPECT_TRUE(lo.consolidated);
    EXPECT_TRUE(hi.consolidated);
    EXPECT_NEAR(lo.normal_stress_mean_Pa, 100e3, 5e3) << seed;  // the servo holds the normal stress
    EXPECT_NEAR(hi.normal_stress_mean_Pa, 300e3, 15e3) << seed;
    EXPECT_GT(hi.peak_shear_Pa, 2.0 * lo.peak_shear_Pa) << seed;
    const PeakEnvelope fit = peak_fit(r);
    EXPECT_LT(std::abs(fit.cohesion_Pa), 0.2 * hi.peak_shear_Pa) << seed << ": c = " << fit.cohesion_Pa;
    EXPECT_GT(fit.friction_angle_deg, 18.0) << seed;
    EXPECT_LT(fit.friction_angle_deg, 35.0) << seed;
    EXPECT_LT(lo.inertial_number, 1e-3);
    EXPECT_TRUE(lo.warnings.empty()) << lo.warnings.front();
    EXPECT_GT(lo.curve.size(), 50u);
    EXPECT_GT(lo.specimen_height_m, 0.015);
    EXPECT_LT(lo.specimen_height_m, 0.03);
  }
}

// JKR adhesion raises the strength where the adhesive force outweighs the contact force: at 3 and
// 6 kPa (a pull-off 3 pi gamma R* = 0.34 N at gamma = 20 J/m^2 x (2/1.5)^2, R* = 1 mm, against
// sigma d^2 = 0.05-0.1 N per contact). Measured, seed means of the peaks at 3 and 6 kPa, seeds
// 1-3: Table 6 2.75, 3.07, 3.43 kPa; gamma = 20: 5.00, 5.72, 4.35 kPa (+1.95 kPa, 4.4 SE). At
// 10-25 kPa the rise is ~2 kPa against a seed sd of 1.5 (2 SE over 3 seeds), at 50-100 kPa it
// is lost in the scatter (+2.5 +- 3.7 kPa in c, gamma up to 60 J/m^2 alike), and a one-seed c at
// 100 / 300 kPa read +9.3 or +3.6 kPa on two trajectories of the same physics: the adhesion
// also loosens the fill, which costs friction. The claim: the rise of the seed means over three
// seeds per set exceeds three standard errors and 1 kPa.
TEST(ShearRig, JkrSurfaceEnergyRaisesLowStressStrength) {
  SoilParameters sticky;
  sticky.jkr_surface_energy_J_m2 = 20.0;
  auto strengths_kPa = [](const SoilParameters& p) {
    std::vector<double> mean_kPa;
    for (const std::uint64_t seed : {1u, 2u, 3u}) {
      const ShearSeriesResult r = run_shear_series(shear_preset(Preset::quick), p, {3e3, 6e3}, seed);
      EXPECT_TRUE(r.ok) << r.error;
      double sum = 0.0;
      for (const auto& pt : r.points) sum += pt.peak_shear_Pa / 1e3;
      mean_kPa.push_back(sum / static_cast<double>(r.points.size()));
    }
    return mean_kPa;
  };
  auto mean = [](const std::vector<double>& v) { return (v[0] + v[1] + v[2]) / 3.0; };
  auto var_of_mean = [&](const std::vector<double>& v) {
    double ss = 0.0;
    for (double x : v) ss += (x - mean(v)) * (x - mean(v));
    return ss / 2.0 / 3.0;
  };
  const std::vector<double> base = strengths_kPa(SoilParameters{}), jkr = strengths_kPa(sticky);
  const double rise_kPa = mean(jkr) - mean(base), se_kPa = std::sqrt(var_of_mean(jkr) + var_of_mean(base));
  const std::string said = std::to_string(mean(base)) + " -> " + std::to_string(mean(jkr)) + " kPa (SE of the rise " +
                           std::to_string(se_kPa) + ")";
  EXPECT_GT(rise_kPa, 3.0 * se_kPa) << said;
  EXPECT_GT(rise_kPa, 1.0) << said;
  EXPECT_LT(rise_kPa, 25.0) << said;  // the pull-off bound's order (~10 kPa over d^2), not more
  RecordProperty("mean_peak", said);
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
