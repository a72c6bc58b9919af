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
  r.ok = true;
  // The lines through the peaks (10 kPa + 0.5 sigma) and the residuals (8 kPa + 0.45 sigma).
  const EnvelopeLine peak{10e3, std::atan(0.5) * 180 / std::numbers::pi, 1.0};
  const EnvelopeLine residual{8e3, std::atan(0.45) * 180 / std::numbers::pi, 1.0};
  const std::string svg = shear_svg(r, peak, residual);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_EQ(count(svg, "<polyline"), 3u);
  EXPECT_NE(svg.find("c = 10.00 kPa"), std::string::npos) << svg.substr(0, 400);
  EXPECT_NE(svg.find("phi = 26.6 deg"), std::string::npos);
  EXPECT_EQ(count(svg, "'") % 2, 0u);
}

}  // namespace
}  // namespace soilcal::core
