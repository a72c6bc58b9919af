#include "core/rigs/heap_measure.hpp"

#include "core/rigs/range_error.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

namespace soilcal::core {
namespace {

[[noreturn]] void fail(const std::string& field, double v, const std::string& range) {
  throw_out_of_range("measure." + field, v, range);
}

// Topmost surface per bin: bin index -> point.
struct Profile {
  std::map<long, ProfilePoint> bins;
  void add(double r, double h, double width) {
    const long b = static_cast<long>(std::floor(r / width));
    auto [it, inserted] = bins.try_emplace(b, ProfilePoint{r, h, false});
    if (!inserted && h > it->second.h_m) it->second = ProfilePoint{r, h, false};
  }
};

FlankFit fit_flank(const Profile& p, double height, const HeapMeasureSpec& s) {
  FlankFit f;
  for (const auto& [b, pt] : p.bins) f.profile.push_back(pt);
  double own_top = 0.0;
  for (const ProfilePoint& pt : f.profile) own_top = std::max(own_top, pt.h_m);
  const double lo = s.toe_fraction * height, hi = s.top_fraction * own_top;
  // the flank: outward of the outermost point above top_fraction of this profile's own top,
  // down to the first point below toe_fraction of the heap height
  // both end points are kept (the last point above the top threshold, the first below the toe
  // one): they lie on the flank line of a cone, and a near-vertical flank (a standing column)
  // still has two points
  std::size_t begin = 0, end = f.profile.size();
  for (std::size_t k = 0; k < f.profile.size(); ++k)
    if (f.profile[k].h_m > hi) begin = k;
  for (std::size_t k = begin + 1; k < f.profile.size(); ++k)
    if (f.profile[k].h_m < lo) { end = k + 1; break; }
  double n = 0, sr = 0, sh = 0, srr = 0, srh = 0, shh = 0;
  for (std::size_t k = begin; k < end; ++k) {
    ProfilePoint& pt = f.profile[k];
    pt.on_flank = true;
    n += 1; sr += pt.r_m; sh += pt.h_m; srr += pt.r_m * pt.r_m; srh += pt.r_m * pt.h_m; shh += pt.h_m * pt.h_m;
  }
  f.points = static_cast<int>(n);
  if (f.points < s.min_points) return f;
  const double sxx = srr - sr * sr / n, sxy = srh - sr * sh / n, syy = shh - sh * sh / n;
  if (!(sxx > 0.0)) return f;
  f.slope = sxy / sxx;
  f.intercept_m = (sh - f.slope * sr) / n;
  f.r2 = syy > 0.0 ? (sxy * sxy) / (sxx * syy) : 1.0;
  f.angle_deg = std::atan(-f.slope) * 180.0 / std::numbers::pi;
  return f;
}

void mean_sd(const std::vector<double>& v, double& mean, double& sd) {
  mean = sd = 0.0;
  if (v.empty()) return;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  if (v.size() < 2) return;
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  sd = std::sqrt(ss / static_cast<double>(v.size() - 1));
}

}  // namespace

void HeapMeasureSpec::validate() const {
  if (sectors < 1 || sectors > 360) fail("sectors", sectors, "[1, 360]");
  if (!(bin_width_m >= 0.0) || !std::isfinite(bin_width_m)) fail("bin_width_m", bin_width_m, "[0, inf)");
  if (!(top_fraction > 0.0 && top_fraction <= 1.0)) fail("top_fraction", top_fraction, "(toe_fraction, 1]");
  if (!(toe_fraction >= 0.0 && toe_fraction < top_fraction)) fail("toe_fraction", toe_fraction, "[0, top_fraction)");
  if (min_points < 2) fail("min_points", min_points, "[2, inf)");
  if (!std::isfinite(center_x_m) || !std::isfinite(center_y_m) || !std::isfinite(base_z_m))
    throw std::invalid_argument("measure.center_x_m, center_y_m and base_z_m must be finite");
}

HeapMeasurement measure_heap(const std::vector<Vec3>& x, const std::vector<double>& rad, const HeapMeasureSpec& s) {
  s.validate();
  if (x.size() != rad.size())
    throw std::invalid_argument("measure_heap: " + std::to_string(x.size()) + " centres but " +
                                std::to_string(rad.size()) + " radii");
  HeapMeasurement m;
  if (x.empty()) return m;
  double mean_r = 0.0, top = -1e300;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mean_r += rad[i];
    top = std::max(top, x[i].z + rad[i]);
  }
  mean_r /= static_cast<double>(x.size());
  const double w = s.bin_width_m > 0.0 ? s.bin_width_m : mean_r;
  m.bin_width_m = w;
  m.heap_height_m = top - s.base_z_m;

  std::vector<Profile> sectors(static_cast<std::size_t>(s.sectors));
  std::vector<Profile> sil(4);  // -x, +x, -y, +y
  const double two_pi = 2.0 * std::numbers::pi;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double dx = x[i].x - s.center_x_m, dy = x[i].y - s.center_y_m;
    const double h = x[i].z + rad[i] - s.base_z_m;
    const double r = std::hypot(dx, dy);
    double phi = std::atan2(dy, dx);
    if (phi < 0.0) phi += two_pi;
    const auto k = std::min<std::size_t>(static_cast<std::size_t>(phi / two_pi * s.sectors), sectors.size() - 1);
    sectors[k].add(r, h, w);
    sil[dx < 0.0 ? 0 : 1].add(std::abs(dx), h, w);
    sil[dy < 0.0 ? 2 : 3].add(std::abs(dy), h, w);
  }

  std::vector<double> angles, feet;
  for (const Profile& p : sectors) {
    FlankFit f = fit_flank(p, m.heap_height_m, s);
    m.sectors_deg.push_back(f.angle_deg);
    if (f.angle_deg) {
      angles.push_back(*f.angle_deg);
      if (f.slope < 0.0) feet.push_back(-f.intercept_m / f.slope);
    }
    m.sector_fits.push_back(std::move(f));
  }
  m.valid_sectors = static_cast<int>(angles.size());
  mean_sd(angles, m.aor_deg, m.aor_sd_deg);
  double foot_sd = 0.0;
  mean_sd(feet, m.base_radius_m, foot_sd);

  std::vector<double> sil_angles;
  for (const Profile& p : sil) {
    FlankFit f = fit_flank(p, m.heap_height_m, s);
    if (f.angle_deg) sil_angles.push_back(*f.angle_deg);
    m.silhouette_fits.push_back(std::move(f));
  }
  mean_sd(sil_angles, m.silhouette_deg, m.silhouette_sd_deg);
  return m;
}

}  // namespace soilcal::core
