#include "core/rigs/heap_measure.hpp"

#include "core/range_error.hpp"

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

// Least-squares line h = a + b r through the profile points marked on_flank.
void fit_line(FlankFit& f, int min_points) {
  double n = 0, sr = 0, sh = 0, srr = 0, srh = 0, shh = 0;
  for (const ProfilePoint& pt : f.profile) {
    if (!pt.on_flank) continue;
    n += 1;
    sr += pt.r_m;
    sh += pt.h_m;
    srr += pt.r_m * pt.r_m;
    srh += pt.r_m * pt.h_m;
    shh += pt.h_m * pt.h_m;
  }
  f.points = static_cast<int>(n);
  if (f.points < min_points) return;
  const double sxx = srr - sr * sr / n, sxy = srh - sr * sh / n, syy = shh - sh * sh / n;
  if (!(sxx > 0.0)) return;
  f.slope = sxy / sxx;
  f.intercept_m = (sh - f.slope * sr) / n;
  f.r2 = syy > 0.0 ? (sxy * sxy) / (sxx * syy) : 1.0;
  f.angle_deg = std::atan(-f.slope) * 180.0 / std::numbers::pi;
}

FlankFit fit_flank(std::vector<ProfilePoint> profile, double height, const HeapMeasureSpec& s) {
  FlankFit f;
  f.profile = std::move(profile);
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
    if (f.profile[k].h_m < lo) {
      end = k + 1;
      break;
    }
  for (std::size_t k = begin; k < end; ++k) f.profile[k].on_flank = true;
  fit_line(f, s.min_points);
  return f;
}

FlankFit fit_flank(const Profile& p, double height, const HeapMeasureSpec& s) {
  std::vector<ProfilePoint> profile;
  for (const auto& [b, pt] : p.bins) profile.push_back(pt);
  return fit_flank(std::move(profile), height, s);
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

// Mean and sd of the angles present in fits; returns how many there were.
int fit_angles_mean_sd(const std::vector<FlankFit>& fits, double& mean, double& sd) {
  std::vector<double> a;
  for (const FlankFit& f : fits)
    if (f.angle_deg) a.push_back(*f.angle_deg);
  mean_sd(a, mean, sd);
  return static_cast<int>(a.size());
}

// Height of the heap's top surface seen from above: on square cells of side `cell_m`, the
// highest point of any sphere over the cell's centre, above the base (0: the plate).
struct HeightMap {
  double x0 = 0.0, y0 = 0.0, cell_m = 0.0;
  long nx = 0, ny = 0;
  std::vector<double> h_m;
  double cx(long i) const { return x0 + (static_cast<double>(i) + 0.5) * cell_m; }
  double cy(long j) const { return y0 + (static_cast<double>(j) + 0.5) * cell_m; }
};

// A cell no sphere covers (h = 0) with at least two covered neighbours of four is a gap
// between spheres, not the plate: it gets their mean height (two passes, from a copy).
void fill_holes(HeightMap& map) {
  for (int pass = 0; pass < 2; ++pass) {
    const std::vector<double> h = map.h_m;
    for (long j = 1; j + 1 < map.ny; ++j)
      for (long i = 1; i + 1 < map.nx; ++i) {
        const auto k = static_cast<std::size_t>(j * map.nx + i);
        if (h[k] > 0.0) continue;
        double sum = 0.0;
        int n = 0;
        for (const std::size_t q :
             {k - 1, k + 1, k - static_cast<std::size_t>(map.nx), k + static_cast<std::size_t>(map.nx)})
          if (h[q] > 0.0) sum += h[q], ++n;
        if (n >= 2) map.h_m[k] = sum / n;
      }
  }
}

// The map covers the spheres whose top is above `z_min_m` (the rest cannot reach the band or
// the envelope above the toe), so a stray particle far out does not blow up the grid.
HeightMap height_map(const std::vector<Vec3>& x, const std::vector<double>& rad, double base, double z_min_m,
                     double cell_m) {
  HeightMap map;
  double lx = 1e300, ly = 1e300, hx = -1e300, hy = -1e300;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i].z + rad[i] - base <= z_min_m) continue;
    lx = std::min(lx, x[i].x - rad[i]), ly = std::min(ly, x[i].y - rad[i]);
    hx = std::max(hx, x[i].x + rad[i]), hy = std::max(hy, x[i].y + rad[i]);
  }
  if (!(hx > lx)) return map;
  constexpr double max_cells = 4e6;  // ~32 MB; coarser cells beyond
  map.cell_m = std::max(cell_m, std::sqrt((hx - lx) * (hy - ly) / max_cells));
  map.x0 = lx, map.y0 = ly;
  map.nx = static_cast<long>(std::ceil((hx - lx) / map.cell_m));
  map.ny = static_cast<long>(std::ceil((hy - ly) / map.cell_m));
  map.h_m.assign(static_cast<std::size_t>(map.nx * map.ny), 0.0);
  const double c = map.cell_m;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double a = rad[k];
    const long i0 = std::max(0L, static_cast<long>(std::floor((x[k].x - a - lx) / c)));
    const long i1 = std::min(map.nx - 1, static_cast<long>(std::floor((x[k].x + a - lx) / c)));
    const long j0 = std::max(0L, static_cast<long>(std::floor((x[k].y - a - ly) / c)));
    const long j1 = std::min(map.ny - 1, static_cast<long>(std::floor((x[k].y + a - ly) / c)));
    for (long j = j0; j <= j1; ++j)
      for (long i = i0; i <= i1; ++i) {
        const double dx = map.cx(i) - x[k].x, dy = map.cy(j) - x[k].y, d2 = dx * dx + dy * dy;
        if (d2 >= a * a) continue;
        double& h = map.h_m[static_cast<std::size_t>(j * map.nx + i)];
        h = std::max(h, x[k].z + std::sqrt(a * a - d2) - base);
      }
  }
  fill_holes(map);
  return map;
}

// `flanks`: per wedge, the mean map height in radial bins of width w, fitted in the band.
std::vector<FlankFit> azimuth_fits(const HeightMap& map, const HeapMeasureSpec& s, double w, double height) {
  const double two_pi = 2.0 * std::numbers::pi;
  struct Sum {
    double r = 0, h = 0, n = 0;
  };
  std::vector<std::map<long, Sum>> wedges(static_cast<std::size_t>(s.flank_azimuths));
  for (long j = 0; j < map.ny; ++j)
    for (long i = 0; i < map.nx; ++i) {
      const double dx = map.cx(i) - s.center_x_m, dy = map.cy(j) - s.center_y_m, r = std::hypot(dx, dy);
      double phi = std::atan2(dy, dx);
      if (phi < 0.0) phi += two_pi;
      const auto k = std::min(static_cast<std::size_t>(phi / two_pi * s.flank_azimuths), wedges.size() - 1);
      const double h = map.h_m[static_cast<std::size_t>(j * map.nx + i)];
      if (!(h > 0.0)) continue;  // the plate
      Sum& b = wedges[k][static_cast<long>(std::floor(r / w))];
      b.r += r, b.h += h, b.n += 1;
    }
  std::vector<FlankFit> fits;
  for (const auto& wedge : wedges) {
    std::vector<ProfilePoint> profile;
    for (const auto& [bin, b] : wedge) profile.push_back({b.r / b.n, b.h / b.n, false});
    fits.push_back(fit_flank(std::move(profile), height, s));
  }
  return fits;
}

// `views`: the side outline in each view direction (bins of width c along the view's
// horizontal axis u, top of the sphere discs), both flanks fitted in the band.
std::vector<FlankFit> view_fits(const std::vector<Vec3>& x, const std::vector<double>& rad, const HeapMeasureSpec& s,
                                double c, double height) {
  double reach = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k)
    reach = std::max(reach, std::hypot(x[k].x - s.center_x_m, x[k].y - s.center_y_m) + rad[k]);
  const long half = static_cast<long>(std::ceil(reach / c)) + 1;  // bins -half .. half-1
  std::vector<FlankFit> fits;
  for (int v = 0; v < s.silhouette_views; ++v) {
    const double psi = v * std::numbers::pi / s.silhouette_views, cu = std::cos(psi), su = std::sin(psi);
    std::vector<double> top(static_cast<std::size_t>(2 * half), -1.0);  // -1: no particle
    for (std::size_t k = 0; k < x.size(); ++k) {
      const double u = (x[k].x - s.center_x_m) * cu + (x[k].y - s.center_y_m) * su, a = rad[k];
      for (long b = static_cast<long>(std::floor((u - a) / c)); b <= static_cast<long>(std::floor((u + a) / c)); ++b) {
        const double du = (static_cast<double>(b) + 0.5) * c - u;
        if (du * du >= a * a) continue;
        double& t = top[static_cast<std::size_t>(b + half)];
        t = std::max(t, x[k].z + std::sqrt(a * a - du * du) - s.base_z_m);
      }
    }
    std::vector<ProfilePoint> neg, pos;
    for (long b = 0; b < 2 * half; ++b) {
      const double t = top[static_cast<std::size_t>(b)], uc = (static_cast<double>(b - half) + 0.5) * c;
      if (t < 0.0) continue;
      (uc < 0.0 ? neg : pos).push_back({std::abs(uc), t, false});
    }
    std::reverse(neg.begin(), neg.end());  // ordered by r
    fits.push_back(fit_flank(std::move(neg), height, s));
    fits.push_back(fit_flank(std::move(pos), height, s));
  }
  return fits;
}

// `envelope`: volume and centroid of the height map above z0 (see the header).
void envelope_estimate(const HeightMap& map, double z0, HeapMeasurement& m) {
  double v = 0.0, first = 0.0;
  for (double h : map.h_m)
    if (h > z0) v += h - z0, first += 0.5 * (h - z0) * (h - z0);
  if (!(v > 0.0)) return;
  const double zc = first / v;
  m.envelope_volume_m3 = v * map.cell_m * map.cell_m;
  m.envelope_centroid_m = zc;
  m.envelope_deg = std::atan(std::sqrt(64.0 * std::numbers::pi * zc * zc * zc / (3.0 * m.envelope_volume_m3))) * 180.0 /
                   std::numbers::pi;
}

// `centroid`: mass moments of the particles whose centre is above z0 (see the header).
std::optional<double> centroid_estimate(const std::vector<Vec3>& x, const std::vector<double>& rad, double base,
                                        double z0) {
  double m = 0, mx = 0, my = 0, mz = 0, mrr = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double z = x[k].z - base - z0;
    if (z <= 0.0) continue;
    const double w = rad[k] * rad[k] * rad[k];
    // a sphere's own moment about a vertical axis through its centre: (2/5) m a^2
    m += w, mx += w * x[k].x, my += w * x[k].y, mz += w * z,
        mrr += w * (x[k].x * x[k].x + x[k].y * x[k].y + 0.4 * rad[k] * rad[k]);
  }
  if (!(m > 0.0)) return std::nullopt;
  const double xc = mx / m, yc = my / m, zc = mz / m;
  const double r2 = mrr / m - xc * xc - yc * yc;  // about the axis through the centre of mass
  if (!(r2 > 0.0)) return std::nullopt;
  return std::atan(4.0 * zc / std::sqrt(10.0 * r2 / 3.0)) * 180.0 / std::numbers::pi;
}

void measure_whole_heap(const std::vector<Vec3>& x, const std::vector<double>& rad, const HeapMeasureSpec& s,
                        HeapMeasurement& m) {
  const double lo = s.toe_fraction * m.heap_height_m;
  const double w = m.bin_width_m, cell = 0.5 * w;
  const HeightMap map = height_map(x, rad, s.base_z_m, lo, cell);
  m.azimuth_fits = azimuth_fits(map, s, w, m.heap_height_m);
  m.valid_flanks = fit_angles_mean_sd(m.azimuth_fits, m.flank_deg, m.flank_sd_deg);
  m.view_fits = view_fits(x, rad, s, cell, m.heap_height_m);
  m.valid_views = fit_angles_mean_sd(m.view_fits, m.views_deg, m.views_sd_deg);
  envelope_estimate(map, lo, m);
  m.centroid_deg = centroid_estimate(x, rad, s.base_z_m, lo);
}

}  // namespace

void HeapMeasureSpec::validate() const {
  if (sectors < 1 || sectors > 360) fail("sectors", sectors, "[1, 360]");
  if (!(bin_width_m >= 0.0) || !std::isfinite(bin_width_m)) fail("bin_width_m", bin_width_m, "[0, inf)");
  if (!(top_fraction > 0.0 && top_fraction <= 1.0)) fail("top_fraction", top_fraction, "(toe_fraction, 1]");
  if (!(toe_fraction >= 0.0 && toe_fraction < top_fraction)) fail("toe_fraction", toe_fraction, "[0, top_fraction)");
  if (min_points < 2) fail("min_points", min_points, "[2, inf)");
  if (flank_azimuths < 1 || flank_azimuths > 360) fail("flank_azimuths", flank_azimuths, "[1, 360]");
  if (silhouette_views < 1 || silhouette_views > 180) fail("silhouette_views", silhouette_views, "[1, 180]");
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
  measure_whole_heap(x, rad, s, m);
  return m;
}

std::string_view heap_estimator_name(HeapEstimator e) {
  switch (e) {
    case HeapEstimator::sectors: return "sectors";
    case HeapEstimator::silhouette: return "silhouette";
    case HeapEstimator::flanks: return "flanks";
    case HeapEstimator::views: return "views";
    case HeapEstimator::envelope: return "envelope";
    case HeapEstimator::centroid: return "centroid";
  }
  return "?";
}

HeapEstimator heap_estimator_from_name(std::string_view name) {
  for (HeapEstimator e : all_heap_estimators)
    if (heap_estimator_name(e) == name) return e;
  throw std::invalid_argument(
      "estimator = '" + std::string(name) +
      "' is not one of the allowed values: sectors, silhouette, flanks, views, envelope, centroid");
}

std::vector<HeapEstimate> heap_estimates(const HeapMeasurement& m) {
  auto of_fits = [](HeapEstimator e, const std::vector<FlankFit>& fits, double deg, double sd, int n) {
    HeapEstimate h{e, n > 0 ? std::optional<double>(deg) : std::nullopt, sd, n, {}};
    for (const FlankFit& f : fits) h.parts_deg.push_back(f.angle_deg);
    return h;
  };
  auto whole = [](HeapEstimator e, std::optional<double> deg) { return HeapEstimate{e, deg, 0.0, deg ? 1 : 0, {}}; };
  return {of_fits(HeapEstimator::sectors, m.sector_fits, m.aor_deg, m.aor_sd_deg, m.valid_sectors),
          of_fits(HeapEstimator::silhouette, m.silhouette_fits, m.silhouette_deg, m.silhouette_sd_deg,
                  static_cast<int>(std::count_if(m.silhouette_fits.begin(), m.silhouette_fits.end(),
                                                 [](const FlankFit& f) { return f.angle_deg.has_value(); }))),
          of_fits(HeapEstimator::flanks, m.azimuth_fits, m.flank_deg, m.flank_sd_deg, m.valid_flanks),
          of_fits(HeapEstimator::views, m.view_fits, m.views_deg, m.views_sd_deg, m.valid_views),
          whole(HeapEstimator::envelope, m.envelope_deg),
          whole(HeapEstimator::centroid, m.centroid_deg)};
}

}  // namespace soilcal::core
