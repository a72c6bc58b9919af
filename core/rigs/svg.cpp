#include "core/rigs/svg.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace soilcal::core {
namespace {

std::string f1(double v) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  s << v;
  return s.str();
}
std::string f2(double v) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(2);
  s << v;
  return s.str();
}

// Maps data coordinates to a panel of the picture.
struct Panel {
  double x0, y0, w, h;  // pixels
  double xmin, xmax, ymin, ymax;
  [[nodiscard]] double px(double x) const { return x0 + (x - xmin) / (xmax - xmin) * w; }
  [[nodiscard]] double py(double y) const { return y0 + h - (y - ymin) / (ymax - ymin) * h; }
};

void axes(std::ostringstream& o, const Panel& p, const std::string& xlabel, const std::string& ylabel, int ticks = 5) {
  o << "<rect x='" << p.x0 << "' y='" << p.y0 << "' width='" << p.w << "' height='" << p.h
    << "' fill='none' stroke='#444'/>\n";
  for (int i = 0; i <= ticks; ++i) {
    const double xv = p.xmin + (p.xmax - p.xmin) * i / ticks, yv = p.ymin + (p.ymax - p.ymin) * i / ticks;
    o << "<text x='" << p.px(xv) << "' y='" << p.y0 + p.h + 14 << "' font-size='10' text-anchor='middle'>" << f1(xv)
      << "</text>\n";
    o << "<text x='" << p.x0 - 4 << "' y='" << p.py(yv) + 3 << "' font-size='10' text-anchor='end'>" << f1(yv)
      << "</text>\n";
  }
  o << "<text x='" << p.x0 + p.w / 2 << "' y='" << p.y0 + p.h + 30 << "' font-size='11' text-anchor='middle'>" << xlabel
    << "</text>\n";
  o << "<text x='" << p.x0 - 36 << "' y='" << p.y0 + p.h / 2
    << "' font-size='11' text-anchor='middle' transform='rotate(-90 " << p.x0 - 36 << " " << p.y0 + p.h / 2 << ")'>"
    << ylabel << "</text>\n";
}

const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};

// The fitted flank as a line from the first to the last flank point, in (r, h).
bool flank_ends(const FlankFit& f, double& r0, double& r1) {
  if (!f.angle_deg) return false;
  r0 = 1e300;
  r1 = -1e300;
  for (const ProfilePoint& p : f.profile)
    if (p.on_flank) {
      r0 = std::min(r0, p.r_m);
      r1 = std::max(r1, p.r_m);
    }
  return r1 > r0;
}

}  // namespace

std::string heap_svg(const std::vector<Vec3>& x, const std::vector<double>& rad, const HeapMeasurement& m,
                     const std::string& title) {
  double ext = 0.01;
  for (std::size_t i = 0; i < x.size(); ++i) ext = std::max(ext, std::abs(x[i].x) + rad[i]);
  ext = std::min(ext, 3.0 * std::max(m.base_radius_m, 0.01));
  const double hmax = std::max(m.heap_height_m * 1.15, 0.01);
  const double mm = 1e3;
  std::ostringstream o;
  const double W = 900, H = 420;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H << "' viewBox='0 0 " << W << " " << H
    << "' font-family='sans-serif'>\n<rect width='100%' height='100%' fill='white'/>\n";
  o << "<text x='10' y='18' font-size='13'>" << title << " AoR " << f2(m.aor_deg) << " &#177; " << f2(m.aor_sd_deg)
    << " deg (" << m.valid_sectors << " sectors), silhouette " << f2(m.silhouette_deg) << " deg, height "
    << f1(m.heap_height_m * mm) << " mm, base radius " << f1(m.base_radius_m * mm) << " mm</text>\n";
  // side view, equal scales
  const double pw = 520, ph = pw * hmax / (2 * ext);
  const Panel side{50, 40, pw, std::min(ph, 320.0), -ext * mm, ext * mm, 0, (std::min(ph, 320.0) / pw) * 2 * ext * mm};
  axes(o, side, "x [mm] (side view along y)", "z [mm]");
  const double scale = side.w / (side.xmax - side.xmin);
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (std::abs(x[i].x) > ext) continue;
    o << "<circle cx='" << f1(side.px(x[i].x * mm)) << "' cy='" << f1(side.py(x[i].z * mm)) << "' r='"
      << f2(std::max(0.6, rad[i] * mm * scale)) << "' fill='#c8a46e' fill-opacity='0.5' stroke='none'/>\n";
  }
  for (int k = 0; k < 2 && k < static_cast<int>(m.silhouette_fits.size()); ++k) {
    const FlankFit& f = m.silhouette_fits[static_cast<std::size_t>(k)];
    double r0 = 0, r1 = 0;
    if (!flank_ends(f, r0, r1)) continue;
    const double sgn = k == 0 ? -1.0 : 1.0;
    const double h0 = f.intercept_m + f.slope * r0, h1 = f.intercept_m + f.slope * r1;
    o << "<line x1='" << f1(side.px(sgn * r0 * mm)) << "' y1='" << f1(side.py(h0 * mm)) << "' x2='"
      << f1(side.px(sgn * r1 * mm)) << "' y2='" << f1(side.py(h1 * mm)) << "' stroke='#d62728' stroke-width='2.5'/>\n";
    o << "<text x='" << f1(side.px(sgn * 0.5 * (r0 + r1) * mm) + sgn * 14) << "' y='"
      << f1(side.py(0.5 * (h0 + h1) * mm) - 8) << "' font-size='13' fill='#d62728' text-anchor='middle'>"
      << f1(*f.angle_deg) << "&#176;</text>\n";
  }
  // sector profiles
  const double rmax = std::max(ext, m.base_radius_m * 1.2);
  const Panel prof{640, 40, 240, 240, 0, rmax * mm, 0, hmax * mm};
  axes(o, prof, "r [mm] (sector profiles)", "h [mm]", 4);
  for (std::size_t k = 0; k < m.sector_fits.size(); ++k) {
    const FlankFit& f = m.sector_fits[k];
    const char* c = kColors[k % 8];
    for (const ProfilePoint& p : f.profile)
      if (p.r_m <= rmax)
        o << "<circle cx='" << f1(prof.px(p.r_m * mm)) << "' cy='" << f1(prof.py(p.h_m * mm)) << "' r='"
          << (p.on_flank ? 2.2 : 1.2) << "' fill='" << c << "'/>\n";
    double r0 = 0, r1 = 0;
    if (flank_ends(f, r0, r1))
      o << "<line x1='" << f1(prof.px(r0 * mm)) << "' y1='" << f1(prof.py((f.intercept_m + f.slope * r0) * mm))
        << "' x2='" << f1(prof.px(r1 * mm)) << "' y2='" << f1(prof.py((f.intercept_m + f.slope * r1) * mm))
        << "' stroke='" << c << "' stroke-width='1.2'/>\n";
  }
  double ty = 310;
  for (std::size_t k = 0; k < m.sectors_deg.size(); ++k, ty += 12)
    o << "<text x='640' y='" << ty << "' font-size='10' fill='" << kColors[k % 8] << "'>sector " << k << ": "
      << (m.sectors_deg[k] ? f1(*m.sectors_deg[k]) + " deg" : std::string("no flank")) << "</text>\n";
  o << "</svg>\n";
  return o.str();
}

std::string aor_svg(const AorResult& r) {
  return heap_svg(r.positions_m, r.radii_m, r.measurement,
                  "AoR rig (" + r.preset + ", seed " + std::to_string(r.seed) + "):");
}

std::string shear_svg(const ShearSeriesResult& r, const EnvelopeLine& peak, const EnvelopeLine& residual) {
  std::ostringstream o;
  const double W = 900, H = 380;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H << "' viewBox='0 0 " << W << " " << H
    << "' font-family='sans-serif'>\n<rect width='100%' height='100%' fill='white'/>\n";
  double dmax = 1e-3, tmax = 1.0, smax = 1.0;
  for (const ShearResult& p : r.points) {
    smax = std::max(smax, p.normal_stress_target_Pa / 1e3);
    for (const ShearCurvePoint& c : p.curve) {
      dmax = std::max(dmax, c.displacement_m);
      tmax = std::max(tmax, c.shear_stress_Pa / 1e3);
    }
  }
  tmax *= 1.1;
  o << "<text x='10' y='18' font-size='13'>Direct shear: peak c = " << f2(peak.cohesion_Pa / 1e3)
    << " kPa, phi = " << f1(peak.friction_angle_deg) << " deg, R^2 = " << f2(peak.r2)
    << "; residual c = " << f2(residual.cohesion_Pa / 1e3) << " kPa, phi = " << f1(residual.friction_angle_deg)
    << " deg</text>\n";
  const Panel curve{60, 40, 360, 280, 0, dmax * 1e3, 0, tmax};
  axes(o, curve, "shear displacement [mm]", "shear stress [kPa]");
  for (std::size_t k = 0; k < r.points.size(); ++k) {
    const ShearResult& p = r.points[k];
    o << "<polyline fill='none' stroke='" << kColors[k % 8] << "' stroke-width='1.5' points='";
    for (const ShearCurvePoint& c : p.curve)
      o << f1(curve.px(c.displacement_m * 1e3)) << "," << f1(curve.py(c.shear_stress_Pa / 1e3)) << " ";
    o << "'/>\n<text x='" << curve.x0 + 8 << "' y='" << curve.y0 + 14 + 13 * static_cast<double>(k)
      << "' font-size='11' fill='" << kColors[k % 8] << "'>" << f1(p.normal_stress_target_Pa / 1e3) << " kPa";
    if (p.bonds_formed > 0) o << " (bonds: " << p.bonds_formed << " formed, " << p.bonds_broken << " broken)";
    o << "</text>\n";
    // broken bonds over displacement: dashed, scaled so that all bonds broken = the top of the axis
    if (p.bonds_formed > 0) {
      o << "<polyline fill='none' stroke='" << kColors[k % 8] << "' stroke-width='1' stroke-dasharray='4,3' points='";
      for (std::size_t i = 0; i < p.curve.size() && i < p.intact_bonds.size(); ++i) {
        const double broken = static_cast<double>(p.bonds_formed - std::min(p.bonds_formed, p.intact_bonds[i]));
        o << f1(curve.px(p.curve[i].displacement_m * 1e3)) << ","
          << f1(curve.py(tmax * broken / static_cast<double>(p.bonds_formed))) << " ";
      }
      o << "'/>\n";
    }
  }
  const double top = std::max(tmax, smax * 0.8);
  const Panel ts{500, 40, 360, 280, 0, smax * 1.1, 0, top};
  axes(o, ts, "normal stress [kPa]", "shear strength [kPa]");
  for (const ShearResult& p : r.points) {
    o << "<circle cx='" << f1(ts.px(p.normal_stress_target_Pa / 1e3)) << "' cy='" << f1(ts.py(p.peak_shear_Pa / 1e3))
      << "' r='4' fill='#d62728'/>\n";
    o << "<rect x='" << f1(ts.px(p.normal_stress_target_Pa / 1e3) - 3) << "' y='"
      << f1(ts.py(p.residual_shear_Pa / 1e3) - 3) << "' width='6' height='6' fill='#1f77b4'/>\n";
  }
  auto line = [&](const EnvelopeLine& f, const char* color) {
    const double t = std::tan(f.friction_angle_deg * std::numbers::pi / 180.0);
    const double s1 = smax * 1.1;
    o << "<line x1='" << f1(ts.px(0)) << "' y1='" << f1(ts.py(f.cohesion_Pa / 1e3)) << "' x2='" << f1(ts.px(s1))
      << "' y2='" << f1(ts.py(f.cohesion_Pa / 1e3 + t * s1)) << "' stroke='" << color << "' stroke-width='1.5'/>\n";
  };
  if (r.ok) {
    line(peak, "#d62728");
    line(residual, "#1f77b4");
  }
  bool bonded = false;
  for (const ShearResult& p : r.points) bonded = bonded || p.bonds_formed > 0;
  if (bonded)
    o << "<text x='70' y='" << curve.y0 + curve.h + 48
      << "' font-size='11'>dashed: broken bonds, fraction of those formed (top = all)</text>\n";
  o << "<text x='510' y='58' font-size='11' fill='#d62728'>peak (circles)</text>\n<text x='510' y='72' font-size='11' "
       "fill='#1f77b4'>residual (squares)</text>\n";
  o << "</svg>\n";
  return o.str();
}

std::string tillage_svg(const TillageResult& r) {
  std::ostringstream o;
  const double W = 900, H = 380;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H << "' viewBox='0 0 " << W << " " << H
    << "' font-family='sans-serif'>\n<rect width='100%' height='100%' fill='white'/>\n";
  o << "<text x='10' y='18' font-size='13'>Tillage: draft " << f2(r.draft_N.mean) << " +- " << f2(r.draft_N.sd)
    << " N, vertical " << f2(r.vertical_N.mean) << " N, lateral " << f2(r.lateral_N.mean) << " N (" << r.particles
    << " particles, bulk " << f1(r.bulk_density_kg_m3) << " kg/m^3)</text>\n";
  double dmax = 1e-3, fmin = 0.0, fmax = 1.0;
  for (const TillageSample& s : r.series) {
    dmax = std::max(dmax, s.distance_m);
    fmin = std::min({fmin, s.vertical_N, s.lateral_N});
    fmax = std::max({fmax, s.draft_N, s.vertical_N, s.lateral_N});
  }
  const Panel force{60, 40, 360, 280, 0, dmax * 1e3, fmin * 1.1, fmax * 1.1};
  axes(o, force, "travel [mm]", "force on the tool [N]");
  const struct {
    const char* name;
    double TillageSample::*value;
    const MeanSd& stat;
  } series[] = {{"draft", &TillageSample::draft_N, r.draft_N},
                {"vertical", &TillageSample::vertical_N, r.vertical_N},
                {"lateral", &TillageSample::lateral_N, r.lateral_N}};
  for (std::size_t k = 0; k < 3; ++k) {
    o << "<polyline fill='none' stroke='" << kColors[k] << "' stroke-width='1.5' points='";
    for (const TillageSample& s : r.series)
      o << f1(force.px(s.distance_m * 1e3)) << "," << f1(force.py(s.*series[k].value)) << " ";
    o << "'/>\n<line x1='" << f1(force.px(0)) << "' y1='" << f1(force.py(series[k].stat.mean)) << "' x2='"
      << f1(force.px(dmax * 1e3)) << "' y2='" << f1(force.py(series[k].stat.mean)) << "' stroke='" << kColors[k]
      << "' stroke-dasharray='4,3'/>\n<text x='" << force.x0 + 8 << "' y='" << force.y0 + 14 + 13.0 * k
      << "' font-size='11' fill='" << kColors[k] << "'>" << series[k].name << "</text>\n";
  }
  const FurrowProfile& f = r.furrow;
  if (f.y_m.empty()) return o.str() + "</svg>\n";
  double zmax = 0.0;
  for (std::size_t k = 0; k < f.y_m.size(); ++k) zmax = std::max({zmax, f.before_z_m[k], f.after_z_m[k]});
  const Panel cut{500, 40, 360, 280, 0, f.y_m.back() * 1e3 + f.y_m.front() * 1e3, 0, zmax * 1.1e3};
  axes(o, cut, "across the bin [mm]", "surface height [mm]");
  const char* names[] = {"before", "after"};
  for (int k = 0; k < 2; ++k) {
    const std::vector<double>& z = k == 0 ? f.before_z_m : f.after_z_m;
    o << "<polyline fill='none' stroke='" << kColors[k + 3] << "' stroke-width='1.5' points='";
    for (std::size_t i = 0; i < f.y_m.size(); ++i)
      o << f1(cut.px(f.y_m[i] * 1e3)) << "," << f1(cut.py(z[i] * 1e3)) << " ";
    o << "'/>\n<text x='" << cut.x0 + 8 << "' y='" << cut.y0 + 14 + 13.0 * k << "' font-size='11' fill='"
      << kColors[k + 3] << "'>" << names[k] << " the pull</text>\n";
  }
  return o.str() + "</svg>\n";
}

}  // namespace soilcal::core
