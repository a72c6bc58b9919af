// The statistics of the validation loop (issue 6): envelope comparison and effect attribution,
// on data whose answer is known by construction.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>

#include "doe/effect_attribution.hpp"
#include "doe/shear_envelope.hpp"

namespace soilcal::doe {
namespace {

const std::vector<double> kStress{50, 100, 200, 300};

std::vector<StrengthObservation> specimens(double c, double tan_phi, double noise_sd, int per_level,
                                           std::mt19937_64& rng, double curvature = 0.0) {
  std::normal_distribution<double> noise(0.0, noise_sd);
  std::vector<StrengthObservation> out;
  for (double s : kStress)
    for (int r = 0; r < per_level; ++r) out.push_back({s, c + tan_phi * s + curvature * s * s + noise(rng)});
  return out;
}

TEST(ShearEnvelope, RecoversAnExactLine) {
  std::mt19937_64 rng(1);
  const MohrCoulombEstimate m = fit_envelope(specimens(12.0, 0.5, 0.0, 1, rng));
  EXPECT_NEAR(m.cohesion_kPa, 12.0, 1e-9);
  EXPECT_NEAR(m.friction_angle_deg, std::atan(0.5) * 180 / std::numbers::pi, 1e-9);
  EXPECT_NEAR(m.r2, 1.0, 1e-12);
  EXPECT_THROW(fit_envelope({{50, 1}, {50, 2}, {50, 3}}), std::invalid_argument);
}

// Two points (`soilcal run shear` at two normal stresses): the line through them, no SEs.
TEST(ShearEnvelope, TwoPointsGiveTheLineThroughThem) {
  const MohrCoulombEstimate m = fit_envelope({{100, 12 + 0.6 * 100}, {300, 12 + 0.6 * 300}});
  EXPECT_NEAR(m.cohesion_kPa, 12.0, 1e-12);
  EXPECT_NEAR(m.tan_phi, 0.6, 1e-15);
  EXPECT_NEAR(m.friction_angle_deg, std::atan(0.6) * 180 / std::numbers::pi, 1e-12);
  EXPECT_EQ(m.r2, 1.0);
  EXPECT_EQ(m.n, 2);
  EXPECT_TRUE(std::isnan(m.cohesion_se_kPa));
  EXPECT_THROW(fit_envelope({{100, 1}}), std::invalid_argument);
  EXPECT_THROW(fit_envelope({{100, 1}, {100, 2}}), std::invalid_argument);
  // A comparison still needs a residual on each side.
  EXPECT_THROW(compare_envelopes({{100, 72}, {300, 192}}, {{100, 70}, {200, 130}, {300, 190}}), std::invalid_argument);
}

TEST(ShearEnvelope, IndicatorRegressionEqualsSeparateFits) {
  // With the full interaction the pooled model is two separate lines: b2 = c_meas - c_sim and
  // b3 = tan_meas - tan_sim exactly, whatever the noise.
  std::mt19937_64 rng(2);
  const auto meas = specimens(20.0, 0.55, 3.0, 3, rng);
  const auto sim = specimens(5.0, 0.50, 2.0, 2, rng);
  const EnvelopeComparison c = compare_envelopes(meas, sim);
  EXPECT_NEAR(c.cohesion_offset_kPa, c.measured.cohesion_kPa - c.simulated.cohesion_kPa, 1e-9);
  EXPECT_NEAR(c.slope_offset, c.measured.tan_phi - c.simulated.tan_phi, 1e-12);
  EXPECT_EQ(c.df_residual, 12 + 8 - 4);
  ASSERT_EQ(c.levels.size(), 4u);
  EXPECT_GT(c.levels[0].residual_kPa, 5.0);
}

TEST(ShearEnvelope, SeparatesACohesionOffsetFromAFrictionChange) {
  std::mt19937_64 rng(3);
  const auto sim = specimens(2.0, 0.5, 2.0, 2, rng);
  const EnvelopeComparison offset = compare_envelopes(specimens(22.0, 0.5, 2.0, 3, rng), sim);
  EXPECT_LT(offset.cohesion_offset_p, 1e-4);
  EXPECT_GT(offset.slope_offset_p, 0.01);
  EXPECT_NEAR(offset.cohesion_offset_kPa, 20.0, 4.0);
  EXPECT_TRUE(offset.significant);
  const EnvelopeComparison slope = compare_envelopes(specimens(2.0, 0.65, 2.0, 3, rng), sim);
  EXPECT_LT(slope.slope_offset_p, 1e-4);
  EXPECT_NEAR(slope.slope_offset, 0.15, 0.03);
  EXPECT_TRUE(slope.significant);
}

TEST(ShearEnvelope, FalseAlarmRateIsNearAlpha) {
  // Same envelope, measurement and simulation scatter alike: the joint test may fire in about
  // alpha of the draws (plus the Bonferroni level tests), not more.
  std::mt19937_64 rng(4);
  int alarms = 0;
  const int draws = 400;
  for (int i = 0; i < draws; ++i)
    alarms += compare_envelopes(specimens(5.0, 0.5, 3.0, 3, rng), specimens(5.0, 0.5, 3.0, 2, rng)).significant;
  EXPECT_LE(alarms, draws * 0.10);
  EXPECT_GE(alarms, 1);
}

TEST(ShearEnvelope, ARightModelsRmseIsTheNoiseFloorOnAverage) {
  // Same envelope on both sides: the RMSE is noise only, and its square averages to the floor's
  // (3 specimens against 6 seeds per level, sd 3 kPa: E[RMSE^2] = 9 (1/3 + 1/6) = 4.5 kPa^2).
  std::mt19937_64 rng(6);
  double rmse2 = 0, floor2 = 0;
  const int draws = 2000;
  for (int i = 0; i < draws; ++i) {
    const EnvelopeComparison c = compare_envelopes(specimens(5.0, 0.5, 3.0, 3, rng), specimens(5.0, 0.5, 3.0, 6, rng));
    rmse2 += c.rmse_kPa * c.rmse_kPa / draws;
    floor2 += c.rmse_floor_kPa * c.rmse_floor_kPa / draws;
  }
  EXPECT_NEAR(floor2, 4.5, 0.25);
  EXPECT_NEAR(rmse2 / floor2, 1.0, 0.1);
  // a cohesion offset of 10 kPa lifts the RMSE, not the floor
  const EnvelopeComparison off = compare_envelopes(specimens(15.0, 0.5, 3.0, 3, rng), specimens(5.0, 0.5, 3.0, 6, rng));
  EXPECT_GT(off.rmse_kPa, 3.0 * off.rmse_floor_kPa);
}

TEST(ShearEnvelope, MissingMeasuredLevelIsNamed) {
  std::mt19937_64 rng(5);
  auto meas = specimens(5, 0.5, 1, 3, rng);
  auto sim = specimens(5, 0.5, 1, 1, rng);
  sim.push_back({400, 205});
  sim.push_back({400, 206});
  EXPECT_THROW(compare_envelopes(meas, sim), std::invalid_argument);
}

// Signatures by construction: bonds add a cohesion that saturates with strength; sliding
// friction turns the slope; surface energy adds a little cohesion and raises the AoR a lot.
EffectSignature bonds_signature() {
  EffectSignature s{"bonds", "bond_critical_normal_stress_Pa", false, {0, 1e4, 4e4}, 0, {}, {}};
  for (double v : s.values) {
    std::vector<double> tau;
    for (double sg : kStress) tau.push_back(2 + 0.5 * sg + 30.0 * v / (v + 2e4));
    s.shear_kPa.push_back(tau);
    s.aor_deg.push_back(40.0 + 3.0 * v / 4e4);
  }
  return s;
}
EffectSignature friction_signature() {
  EffectSignature s{"sliding_friction", "soil_soil_static_friction", false, {0.3, 0.734, 0.9}, 1, {}, {}};
  for (double mu : s.values) {
    std::vector<double> tau;
    for (double sg : kStress) tau.push_back(2 + (0.5 + 0.4 * (mu - 0.734)) * sg);
    s.shear_kPa.push_back(tau);
    s.aor_deg.push_back(40.0 + 2.0 * (mu - 0.734));
  }
  return s;
}
EffectSignature surface_energy_signature() {
  EffectSignature s{"surface_energy", "jkr_surface_energy_J_m2", true, {0.1, 0.33, 1.0}, 1, {}, {}};
  for (double g : s.values) {
    std::vector<double> tau;
    for (double sg : kStress) tau.push_back(2 + 0.5 * sg + 20.0 * (g - 0.33));
    s.shear_kPa.push_back(tau);
    s.aor_deg.push_back(40.0 + 30.0 * (g - 0.33));  // +20 deg at the top: far outside the AoR band
  }
  return s;
}

ResidualTarget residual_of(const std::function<double(double)>& dtau) {
  ResidualTarget t;
  t.normal_stress_kPa = kStress;
  for (double s : kStress) {
    t.residual_kPa.push_back(dtau(s));
    t.standard_error_kPa.push_back(1.5);
  }
  t.aor_base_deg = 40.0;
  t.aor_target_deg = 41.0;
  t.aor_sd_deg = 2.0;
  return t;
}

TEST(EffectAttribution, AnOffsetIsBondsAndRecoversTheStrength) {
  const double truth = 1.5e4;
  const double c = 30.0 * truth / (truth + 2e4);
  const auto a = attribute_residual(residual_of([&](double) { return c; }),
                                    {friction_signature(), bonds_signature(), surface_energy_signature()});
  ASSERT_EQ(a.chosen, 0);
  EXPECT_EQ(a.candidates[0].name, "bonds");
  EXPECT_GT(a.candidates[0].explained_fraction, 0.9);
  EXPECT_NEAR(a.candidates[0].value, truth, 0.25 * truth);  // piecewise-linear signature: coarse
  // surface energy could explain the offset but only by leaving the AoR band
  for (const auto& k : a.candidates)
    if (k.name == "surface_energy") {
      EXPECT_LT(k.explained_fraction, 0.5);
    }
}

TEST(EffectAttribution, ASlopeIsFriction) {
  const auto a = attribute_residual(residual_of([](double s) { return 0.4 * (0.6 - 0.734) * s; }),
                                    {bonds_signature(), friction_signature(), surface_energy_signature()});
  ASSERT_EQ(a.chosen, 0);
  EXPECT_EQ(a.candidates[0].name, "sliding_friction");
  EXPECT_NEAR(a.candidates[0].value, 0.6, 0.01);
  EXPECT_GT(a.candidates[0].explained_fraction, 0.95);
}

TEST(EffectAttribution, NoiseAloneChoosesNothing) {
  const std::vector<double> noise{1.0, -1.5, 0.8, -0.4};
  int j = 0;
  const auto a = attribute_residual(residual_of([&](double) { return noise[static_cast<std::size_t>(j++)]; }),
                                    {bonds_signature(), friction_signature()});
  EXPECT_EQ(a.chosen, -1);
  EXPECT_NE(a.reason.find("no candidate"), std::string::npos);
}

TEST(EffectAttribution, BadSignaturesAreNamed) {
  auto s = bonds_signature();
  s.values = {0, 4e4, 1e4};
  try {
    attribute_residual(residual_of([](double) { return 1.0; }), {s});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bonds"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("ascending"), std::string::npos);
  }
}

TEST(EffectAttribution, SolveEffectFindsTheQuadraticOptimumUnderTheAorLimit) {
  // tau_j(v) = 0.5 sigma + 0.002 v - 1e-8 v^2 ... measured at v = 3e4; AoR rises 1 deg per 1e4.
  EffectDesign d;
  d.parameter = "bond_critical_normal_stress_Pa";
  d.values = {1e4, 2e4, 3e4, 4e4, 5e4};
  auto tau = [](double s, double v) { return 0.5 * s + 1e-3 * v - 1e-8 * v * v; };
  for (double v : d.values) {
    std::vector<double> row;
    for (double s : kStress) row.push_back(tau(s, v));
    d.shear_kPa.push_back(row);
    d.aor_deg.push_back(40.0 + v / 1e4);
  }
  EffectMeasurement m;
  for (double s : kStress) {
    m.shear_mean_kPa.push_back(tau(s, 3e4));
    m.shear_se_kPa.push_back(1.0);
  }
  m.aor_mean_deg = 43.0;
  m.aor_sd_deg = 2.0;
  const EffectSolution sol = solve_effect(d, m);
  EXPECT_NEAR(sol.value, 3e4, 300.0);
  EXPECT_TRUE(sol.aor_within_sd);
  EXPECT_FALSE(sol.at_bound);
  EXPECT_NEAR(sol.predicted_aor_deg, 43.0, 0.1);
  // the same shear data, an AoR band that ends at v = 2e4: the constraint binds
  m.aor_mean_deg = 40.0;
  m.aor_sd_deg = 2.0;
  const EffectSolution bound = solve_effect(d, m);
  EXPECT_LE(bound.predicted_aor_deg, 42.0 + 1e-6);
  EXPECT_NEAR(bound.value, 2e4, 500.0);
  // an AoR band no value reaches (measured 60 +- 2, the design 41-45): the constraint is dropped
  // and the shear levels still decide, not the end nearest the band
  m.aor_mean_deg = 60.0;
  const EffectSolution unreachable = solve_effect(d, m);
  EXPECT_FALSE(unreachable.aor_within_sd);
  EXPECT_NEAR(unreachable.value, 3e4, 2e3);
  EXPECT_FALSE(unreachable.at_bound);
  // AoR points that scatter 12 deg about their line (seed means of a noisy rig) and shear levels
  // known to 5 kPa: the line's prediction variance weakens the AoR's pull, and the shear decides.
  // On the line alone (+- 2 deg) the AoR band would hold only below 1.6e4.
  d.aor_deg = {70, 50, 75, 45, 60};
  m.aor_mean_deg = 72.0;
  for (double& se : m.shear_se_kPa) se = 5.0;
  const EffectSolution scattered = solve_effect(d, m);
  EXPECT_NEAR(scattered.value, 3e4, 4.5e3);  // 2e4 with the AoR weighed by its sd alone
  EXPECT_TRUE(scattered.aor_within_sd);
}

// The standard preset's recalibration of a hidden surface energy of 0.8 J/m^2 (the issue-16
// study, bench/hidden_effects.sh --preset standard): the AoR is flat and then climbs a cliff, the
// shear levels hardly move and scatter by a few kPa. Measured AoR 35.4 +- 1.95 deg over 10
// heaps. A line through the AoR points put the value on the design's edge (1.0, AoR 39.3 on
// fresh seeds); the quadratic, with the measured mean's variance sd^2 / n, lands near the truth.
TEST(EffectAttribution, SolveEffectFollowsAnAorCliffToTheMeasuredMean) {
  EffectDesign d;
  d.parameter = "jkr_surface_energy_J_m2";
  d.values = {0.33, 0.398, 0.5686, 0.796, 1.0};
  d.aor_deg = {31.33, 30.71, 30.35, 32.64, 39.56};
  d.shear_kPa = {{28.78, 49.47, 98.25, 143.26},
                 {29.15, 49.97, 96.10, 142.77},
                 {29.03, 49.67, 94.41, 137.52},
                 {27.64, 46.91, 93.69, 137.24},
                 {27.02, 52.17, 99.14, 135.70}};
  EffectMeasurement m;
  m.shear_mean_kPa = {26.62, 51.58, 99.02, 144.17};
  m.shear_se_kPa = {0.77, 2.66, 2.64, 4.88};
  m.aor_mean_deg = 35.42;
  m.aor_sd_deg = 1.95;
  m.aor_replicates = 10;
  const EffectSolution s = solve_effect(d, m);
  EXPECT_NEAR(s.value, 0.8, 0.12);
  EXPECT_FALSE(s.at_bound);
  EXPECT_NEAR(s.predicted_aor_deg, 35.42, 1.0);
  EXPECT_TRUE(s.aor_within_sd);
  // the same data with the mean weighed as one heap: the shear levels pull it further
  m.aor_replicates = 1;
  EXPECT_GT(solve_effect(d, m).value, s.value);
}

TEST(EffectAttribution, PooledPointVarianceIsTheVarianceOfOneMean) {
  // groups {1, 3} and {4, 8}: SS 2 + 8 on 2 df, 5 per replicate, 2.5 for a mean of two
  const PointVariance v = pooled_point_variance({{1, 3}, {4, 8}, {7}});
  EXPECT_DOUBLE_EQ(v.var, 2.5);
  EXPECT_DOUBLE_EQ(v.df, 2.0);
  EXPECT_EQ(pooled_point_variance({{1}, {2}}).df, 0.0);
  EXPECT_EQ(pooled_point_variance({}).df, 0.0);
}

// The standard preset's recalibration of a hidden friction of 0.1 (bench/hidden_effects.sh
// --preset standard --only-ci --seed-offset 10): design 0.05-0.224, 2 seeds a point, shared.
// The AoR points sit 0.3 deg about their quadratic (1 df), their seeds scatter 0.75 deg: on the
// curve's own residual the AoR pinned the value at 0.129 (+29 %); on the seeds' scatter the
// shear levels weigh in and it lands within 25 %.
TEST(EffectAttribution, SolveEffectWeighsTheCurvesByTheSeedsScatter) {
  EffectDesign d;
  d.parameter = "sliding_friction";
  d.values = {0.05, 0.1290880965819092, 0.15, 0.2240880965819092};
  d.shear_kPa = {{16.976, 32.865, 58.685, 81.017},
                 {25.612, 43.322, 81.612, 113.144},
                 {26.133, 46.481, 82.807, 122.762},
                 {26.225, 48.107, 96.144, 136.716}};
  d.aor_deg = {27.3667, 33.2632, 33.6542, 34.5513};
  EffectMeasurement m;
  m.shear_mean_kPa = {23.0, 42.0, 73.1, 97.6};
  m.shear_se_kPa = {1.928, 4.075, 5.415, 5.606};
  m.aor_mean_deg = 34.2195;
  m.aor_sd_deg = 1.2202;
  m.aor_replicates = 10;
  const EffectSolution residual_only = solve_effect(d, m);
  EXPECT_GT(residual_only.value, 0.125);
  // the design's own seed pairs at 0.05, 0.129, 0.224
  d.shear_point_variance = {pooled_point_variance({{15.9, 18.1}, {22.5, 28.7}, {25.2, 27.3}}),
                            pooled_point_variance({{33.7, 32.0}, {42.4, 44.2}, {47.7, 48.5}}),
                            pooled_point_variance({{56.7, 60.7}, {81.5, 81.7}, {96.3, 96.0}}),
                            pooled_point_variance({{77.8, 84.2}, {109.1, 117.2}, {140.6, 132.8}})};
  d.aor_point_variance = pooled_point_variance({{27.16, 26.89}, {31.63, 34.22}, {34.23, 34.19}});
  EXPECT_NEAR(d.aor_point_variance.var, 0.565, 0.001);
  const EffectSolution pure = solve_effect(d, m);
  EXPECT_NEAR(pure.value, 0.1, 0.025);
  EXPECT_LT(pure.value, residual_only.value);
  EXPECT_TRUE(pure.aor_within_sd);
  // a variance per level or none
  d.shear_point_variance.pop_back();
  EXPECT_THROW(solve_effect(d, m), std::invalid_argument);
}

// A line per level through 5 values, the AoR flat: the misfit is a parabola in v with curvature
// I = sum b_j^2 / se_j^2, so the 95 % profile interval is v +- 1.96 / sqrt(I).
EffectDesign linear_design(const std::vector<double>& slopes) {
  EffectDesign d;
  d.parameter = "bond_critical_normal_stress_Pa";
  d.values = {0, 1, 2, 3, 4};
  for (double v : d.values) {
    std::vector<double> row;
    for (std::size_t j = 0; j < slopes.size(); ++j) row.push_back(10.0 * static_cast<double>(j + 1) + slopes[j] * v);
    d.shear_kPa.push_back(row);
    d.aor_deg.push_back(40.0);
  }
  return d;
}
EffectMeasurement measured_at(const EffectDesign& d, double v, const std::vector<double>& se) {
  EffectMeasurement m;
  for (std::size_t j = 0; j < se.size(); ++j) {
    const double slope = d.shear_kPa[1][j] - d.shear_kPa[0][j];
    m.shear_mean_kPa.push_back(d.shear_kPa[0][j] + slope * v);
    m.shear_se_kPa.push_back(se[j]);
  }
  m.aor_mean_deg = 40.0;
  m.aor_sd_deg = 2.0;
  m.aor_replicates = 10;
  return m;
}

TEST(EffectAttribution, TheRecalibratedValueCarriesItsProfileInterval) {
  const std::vector<double> slopes{1, 2, 3, 4}, se{1, 1, 2, 2};
  const EffectDesign d = linear_design(slopes);
  EffectMeasurement m = measured_at(d, 2.0, se);
  const double half = 1.959964 / std::sqrt(1 + 4 + 9.0 / 4 + 16.0 / 4);  // 0.584
  const EffectSolution s = solve_effect(d, m);
  EXPECT_NEAR(s.value, 2.0, 1e-3);
  EXPECT_EQ(s.misfit_df, 4);
  EXPECT_NEAR(s.value_interval.dispersion, 1.0, 1e-12);
  EXPECT_NEAR(s.value_interval.low, 2.0 - half, 2e-3);
  EXPECT_NEAR(s.value_interval.high, 2.0 + half, 2e-3);
  EXPECT_FALSE(s.value_interval.open_low || s.value_interval.open_high);
  // levels that disagree by 3 and -1.5 kPa, orthogonal to the slope (1 x 3 + 2 x -1.5 = 0): the
  // same value, a misfit of 11.25 on 4 df, the interval sqrt(11.25 / 4) wider
  m.shear_mean_kPa[0] += 3.0;
  m.shear_mean_kPa[1] -= 1.5;
  const EffectSolution conflict = solve_effect(d, m);
  EXPECT_NEAR(conflict.value, 2.0, 1e-3);
  EXPECT_NEAR(conflict.misfit, 11.25, 1e-3);
  EXPECT_NEAR(conflict.misfit_p, 0.0239, 1e-3);  // chi2(4) tail
  EXPECT_NEAR(conflict.value_interval.high - 2.0, half * std::sqrt(11.25 / 4), 3e-3);
  // measured at the design's end: the interval is open there
  const EffectSolution edge = solve_effect(d, measured_at(d, 4.0, se));
  EXPECT_TRUE(edge.at_bound);
  EXPECT_TRUE(edge.value_interval.open_high);
  EXPECT_DOUBLE_EQ(edge.value_interval.high, 4.0);
  EXPECT_NEAR(edge.value_interval.low, 4.0 - half, 2e-3);
  EXPECT_THROW(solve_effect(d, m, 1.0), std::invalid_argument);
}

// Coverage: measurements drawn about the truth with their stated errors, 400 times. The 95 %
// interval must cover the truth about 95 % of the time; the dispersion's max(1, .) can only widen
// it. Binomial sd at 400 draws: 1.1 %.
TEST(EffectAttribution, TheProfileIntervalCoversTheTruthAtItsLevel) {
  const std::vector<double> slopes{1, 2, 3, 4}, se{1, 1, 2, 2};
  const EffectDesign d = linear_design(slopes);
  std::mt19937_64 rng(16);
  std::normal_distribution<double> z;
  int covered = 0;
  constexpr int kDraws = 400;
  for (int k = 0; k < kDraws; ++k) {
    EffectMeasurement m = measured_at(d, 1.7, se);
    for (std::size_t j = 0; j < se.size(); ++j) m.shear_mean_kPa[j] += se[j] * z(rng);
    const ValueInterval vi = solve_effect(d, m).value_interval;
    covered += vi.low <= 1.7 && 1.7 <= vi.high;
  }
  const double rate = static_cast<double>(covered) / kDraws;
  EXPECT_GE(rate, 0.92);
  EXPECT_LE(rate, 0.995);
}

}  // namespace
}  // namespace soilcal::doe
