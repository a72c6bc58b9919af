// The pictures: well-formed SVG text with the fitted lines and the numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "core/rigs/svg.hpp"

namespace soilcal::core {
namespace {

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

TEST(Svg, HeapPictureHasParticlesFlankLinesAndAngles) {
  std::vector<Vec3> x;
  std::vector<double> r;
  std::mt19937_64 rng(3);
  const double t = std::tan(40.0 * std::numbers::pi / 180.0);
  for (int i = 0; i < 4000; ++i) {
    const double rr = 0.05 * std::sqrt(uniform01(rng)), phi = 2 * std::numbers::pi * uniform01(rng);
    x.push_back({rr * std::cos(phi), rr * std::sin(phi), (0.05 - rr) * t});
    r.push_back(2e-3);
  }
  const HeapMeasurement m = measure_heap(x, r, HeapMeasureSpec{});
  const std::string svg = heap_svg(x, r, m, "test");
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_GT(count(svg, "<circle"), 1000u);
  EXPECT_EQ(count(svg, "stroke='#d62728' stroke-width='2.5'"), 2u);  // left and right flank lines
  EXPECT_NE(svg.find("40.0&#176;"), std::string::npos) << "the fitted angle is printed";
  EXPECT_EQ(count(svg, "'") % 2, 0u);  // attribute quotes balanced
}

TEST(Svg, ShearPictureHasCurvesPointsAndTheMohrCoulombLine) {
  ShearSeriesResult r;
  for (double s : {50e3, 100e3, 200e3}) {
    ShearResult p;
    p.normal_stress_target_Pa = s;
    for (int k = 1; k <= 20; ++k)
      p.curve.push_back({k * 3e-4, (10e3 + 0.5 * s) * std::min(1.0, k / 8.0), 0.0, s, 0.02});
    p.peak_shear_Pa = 10e3 + 0.5 * s;
    p.residual_shear_Pa = 8e3 + 0.45 * s;
    r.points.push_back(p);
  }
  r.peak_fit = fit_mohr_coulomb({50e3, 100e3, 200e3}, {35e3, 60e3, 110e3});
  r.residual_fit = fit_mohr_coulomb({50e3, 100e3, 200e3}, {30.5e3, 53e3, 98e3});
  r.ok = true;
  const std::string svg = shear_svg(r);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_EQ(count(svg, "<polyline"), 3u);
  EXPECT_NE(svg.find("c = 10.00 kPa"), std::string::npos) << svg.substr(0, 400);
  EXPECT_NE(svg.find("phi = 26.6 deg"), std::string::npos);
  EXPECT_EQ(count(svg, "'") % 2, 0u);
}

TEST(ShearRig, MohrCoulombFitRecoversALine) {
  const MohrCoulombFit f = fit_mohr_coulomb({50e3, 100e3, 200e3, 300e3}, {12e3 + 0.6 * 50e3, 12e3 + 0.6 * 100e3,
                                                                          12e3 + 0.6 * 200e3, 12e3 + 0.6 * 300e3});
  EXPECT_NEAR(f.cohesion_Pa, 12e3, 1e-6);
  EXPECT_NEAR(f.friction_angle_deg, std::atan(0.6) * 180 / std::numbers::pi, 1e-9);
  EXPECT_NEAR(f.r2, 1.0, 1e-12);
  EXPECT_THROW(fit_mohr_coulomb({1.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(fit_mohr_coulomb({1.0, 1.0}, {1.0, 2.0}), std::invalid_argument);
}

}  // namespace
}  // namespace soilcal::core
