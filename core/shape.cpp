#include "core/shape.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace soilcal::core {

MassProperties union_mass_properties(const std::vector<SphereElement>& spheres, int resolution) {
  if (spheres.empty()) throw std::invalid_argument("clump template: spheres is empty (need at least 1)");
  if (resolution < 8) throw std::invalid_argument("union_mass_properties: resolution must be >= 8");
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (std::size_t k = 0; k < spheres.size(); ++k) {
    const SphereElement& s = spheres[k];
    if (!(s.radius_m > 0.0))
      throw std::invalid_argument("clump template: spheres[" + std::to_string(k) + "].radius_m must be in (0, inf)");
    lo = {std::min(lo.x, s.center_m.x - s.radius_m), std::min(lo.y, s.center_m.y - s.radius_m),
          std::min(lo.z, s.center_m.z - s.radius_m)};
    hi = {std::max(hi.x, s.center_m.x + s.radius_m), std::max(hi.y, s.center_m.y + s.radius_m),
          std::max(hi.z, s.center_m.z + s.radius_m)};
  }
  const Vec3 ext = hi - lo;
  const double h = std::max({ext.x, ext.y, ext.z}) / resolution;
  const int nx = std::max(1, static_cast<int>(std::ceil(ext.x / h)));
  const int ny = std::max(1, static_cast<int>(std::ceil(ext.y / h)));
  const int nz = std::max(1, static_cast<int>(std::ceil(ext.z / h)));
  std::vector<std::uint8_t> inside(static_cast<std::size_t>(nx) * ny * nz, 0);
  // mark the cells whose centre lies in any sphere (each sphere visits only its bounding box)
  for (const SphereElement& s : spheres) {
    const Vec3 c = s.center_m - lo;
    const int x0 = std::max(0, static_cast<int>(std::floor((c.x - s.radius_m) / h)));
    const int x1 = std::min(nx - 1, static_cast<int>(std::floor((c.x + s.radius_m) / h)));
    const int y0 = std::max(0, static_cast<int>(std::floor((c.y - s.radius_m) / h)));
    const int y1 = std::min(ny - 1, static_cast<int>(std::floor((c.y + s.radius_m) / h)));
    const int z0 = std::max(0, static_cast<int>(std::floor((c.z - s.radius_m) / h)));
    const int z1 = std::min(nz - 1, static_cast<int>(std::floor((c.z + s.radius_m) / h)));
    const double r2 = s.radius_m * s.radius_m;
    for (int k = z0; k <= z1; ++k)
      for (int j = y0; j <= y1; ++j)
        for (int i = x0; i <= x1; ++i) {
          const Vec3 p{(i + 0.5) * h, (j + 0.5) * h, (k + 0.5) * h};
          if (norm_squared(p - c) <= r2) inside[(static_cast<std::size_t>(k) * ny + j) * nx + i] = 1;
        }
  }
  // first and second moments of the marked cells (relative to lo, accumulated exactly in order)
  double count = 0, sx = 0, sy = 0, sz = 0, sxx = 0, syy = 0, szz = 0, sxy = 0, sxz = 0, syz = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        if (!inside[(static_cast<std::size_t>(k) * ny + j) * nx + i]) continue;
        const double x = (i + 0.5) * h, y = (j + 0.5) * h, z = (k + 0.5) * h;
        count += 1;
        sx += x;
        sy += y;
        sz += z;
        sxx += x * x;
        syy += y * y;
        szz += z * z;
        sxy += x * y;
        sxz += x * z;
        syz += y * z;
      }
  const double dv = h * h * h;
  MassProperties m;
  m.volume_m3 = count * dv;
  const double cx = sx / count, cy = sy / count, cz = sz / count;
  m.center_m = lo + Vec3{cx, cy, cz};
  // central second moments; each cell adds its own h^2/12 per axis
  const double cell = h * h / 12.0;
  const double xx = (sxx / count - cx * cx + cell), yy = (syy / count - cy * cy + cell),
               zz = (szz / count - cz * cz + cell);
  const double xy = sxy / count - cx * cy, xz = sxz / count - cx * cz, yz = syz / count - cy * cz;
  Eigen::Matrix3d inertia;
  inertia << yy + zz, -xy, -xz, -xy, xx + zz, -yz, -xz, -yz, xx + yy;
  inertia *= m.volume_m3;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia);
  Eigen::Matrix3d axes = eig.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);  // right-handed
  for (int k = 0; k < 3; ++k) m.principal_m5[k] = eig.eigenvalues()[k];
  const Eigen::Quaterniond q(axes);
  m.principal_axes = normalized(Quaternion{q.w(), q.x(), q.y(), q.z()});
  return m;
}

ClumpTemplate sphere_template(double radius_m) { return {"sphere", {{{0, 0, 0}, radius_m}}}; }

double distance_to_ellipsoid_surface_m(const Vec3& p, double a, double b, double c) {
  // closest surface point x_i = a_i^2 p_i / (a_i^2 + t), with t in (-min a_i^2, 0] the root of
  // F(t) = sum (a_i p_i / (a_i^2 + t))^2 - 1 (Eberly); bisection, zero components nudged so F
  // blows up at the left end
  const double ax[3] = {a, b, c};
  double q[3] = {std::abs(p.x), std::abs(p.y), std::abs(p.z)};
  for (int i = 0; i < 3; ++i) q[i] = std::max(q[i], 1e-9 * ax[i]);
  const double amin2 = std::min({a * a, b * b, c * c});
  auto f = [&](double t) {
    double s = 0;
    for (int i = 0; i < 3; ++i) {
      const double r = ax[i] * q[i] / (ax[i] * ax[i] + t);
      s += r * r;
    }
    return s - 1.0;
  };
  double lo = -amin2, hi = 0.0;
  if (f(0.0) >= 0.0) return 0.0;  // on or outside the surface
  for (int k = 0; k < 200 && hi - lo > 1e-16 * amin2; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= -amin2) break;
    (f(mid) > 0.0 ? lo : hi) = mid;
  }
  const double t = 0.5 * (lo + hi);
  double d2 = 0;
  for (int i = 0; i < 3; ++i) {
    const double x = ax[i] * ax[i] * q[i] / (ax[i] * ax[i] + t);
    d2 += (x - q[i]) * (x - q[i]);
  }
  return std::sqrt(d2);
}

ClumpTemplate ellipsoid_template(double a, double b, double c, int target_spheres) {
  if (!(a > 0 && b > 0 && c > 0)) throw std::invalid_argument("ellipsoid_template: semi-axes must be in (0, inf)");
  if (target_spheres < 1) throw std::invalid_argument("ellipsoid_template: target_spheres must be >= 1");
  ClumpTemplate t{"ellipsoid", {}};
  if (target_spheres == 1) {
    t.spheres.push_back({{0, 0, 0}, std::min({a, b, c})});
    return t;
  }
  const double h = std::cbrt(4.0 / 3.0 * std::numbers::pi * a * b * c / target_spheres);
  const int ni = static_cast<int>(a / h), nj = static_cast<int>(b / h), nk = static_cast<int>(c / h);
  for (int k = -nk; k <= nk; ++k)
    for (int j = -nj; j <= nj; ++j)
      for (int i = -ni; i <= ni; ++i) {
        const Vec3 p{i * h, j * h, k * h};
        if ((p.x / a) * (p.x / a) + (p.y / b) * (p.y / b) + (p.z / c) * (p.z / c) >= 1.0) continue;
        const double r = distance_to_ellipsoid_surface_m(p, a, b, c);
        if (r >= 0.5 * h) t.spheres.push_back({p, r});
      }
  if (t.spheres.empty()) t.spheres.push_back({{0, 0, 0}, std::min({a, b, c})});
  return t;
}

ClumpTemplate cone_template(double height, double base_radius, int spheres) {
  if (!(height > 0 && base_radius > 0))
    throw std::invalid_argument("cone_template: height_m and base_radius_m must be in (0, inf)");
  if (spheres < 1) throw std::invalid_argument("cone_template: spheres must be >= 1");
  ClumpTemplate t{"cone", {}};
  const double slant = std::sqrt(height * height + base_radius * base_radius);
  for (int k = 0; k < spheres; ++k) {
    const double z = height * (k + 0.5) / (spheres + 1);
    // inscribed: distance to the base plane z = 0 and to the side (h - z) R / slant
    const double r = std::min(z, (height - z) * base_radius / slant);
    t.spheres.push_back({{0, 0, z}, r});
  }
  return t;
}

}  // namespace soilcal::core
