#include "core/vtk_writer.hpp"

#include <cmath>
#include <numbers>
#include <vector>

namespace soilcal::core {
namespace {

void header(std::ostream& out, const char* title) {
  out << "# vtk DataFile Version 3.0\n" << title << "\nASCII\nDATASET POLYDATA\n";
}

// any unit vector perpendicular to n
Vec3 perpendicular(const Vec3& n) {
  const Vec3 a = std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const Vec3 u = cross(n, a);
  return u * (1.0 / norm(u));
}

}  // namespace

void write_particles_vtk(std::ostream& out, const World& world) {
  const std::size_t n = world.particle_count();
  out.precision(10);
  header(out, "soilcal particles");
  out << "POINTS " << n << " double\n";
  for (ParticleId i = 0; i < n; ++i) {
    const Vec3 x = world.position_m(i);
    out << x.x << ' ' << x.y << ' ' << x.z << '\n';
  }
  out << "VERTICES " << n << ' ' << 2 * n << '\n';
  for (std::size_t i = 0; i < n; ++i) out << "1 " << i << '\n';
  out << "POINT_DATA " << n << "\nSCALARS radius_m double 1\nLOOKUP_TABLE default\n";
  for (ParticleId i = 0; i < n; ++i) out << world.radius_m(i) << '\n';
  out << "VECTORS velocity_m_s double\n";
  for (ParticleId i = 0; i < n; ++i) {
    const Vec3 v = world.velocity_m_s(i);
    out << v.x << ' ' << v.y << ' ' << v.z << '\n';
  }
  out << "SCALARS id int 1\nLOOKUP_TABLE default\n";
  for (ParticleId i = 0; i < n; ++i) out << i << '\n';
  out << "SCALARS clump_id int 1\nLOOKUP_TABLE default\n";
  for (ParticleId i = 0; i < n; ++i) {
    const auto c = world.clump_of(i);
    out << (c ? static_cast<long>(*c) : -1L) << '\n';
  }
}

void write_walls_vtk(std::ostream& out, const World& world, double plane_half_size_m, int segments) {
  std::vector<Vec3> points;
  std::vector<std::vector<std::size_t>> polys;
  std::vector<std::size_t> owner;
  auto quad = [&](const Vec3& c, const Vec3& u, const Vec3& v, std::size_t wall) {
    const std::size_t k = points.size();
    points.push_back(c - u - v);
    points.push_back(c + u - v);
    points.push_back(c + u + v);
    points.push_back(c - u + v);
    polys.push_back({k, k + 1, k + 2, k + 3});
    owner.push_back(wall);
  };
  for (WallId w = 0; w < world.wall_count(); ++w) {
    std::visit([&](const auto& s) {
      using S = std::decay_t<decltype(s)>;
      if constexpr (std::is_same_v<S, PlaneWall>) {
        const Vec3 u = perpendicular(s.normal), v = cross(s.normal, u);
        quad(s.point_m, plane_half_size_m * u, plane_half_size_m * v, w);
      } else if constexpr (std::is_same_v<S, RectangleWall>) {
        quad(s.center_m, s.half_length_u_m * s.axis_u, s.half_length_v_m * cross(s.normal, s.axis_u), w);
      } else {
        const Vec3 u = perpendicular(s.axis), v = cross(s.axis, u);
        const std::size_t k = points.size();
        for (int j = 0; j < segments; ++j) {
          const double a = 2.0 * std::numbers::pi * j / segments;
          const Vec3 radial = s.radius_m * (std::cos(a) * u + std::sin(a) * v);
          points.push_back(s.center_m - s.half_length_m * s.axis + radial);
          points.push_back(s.center_m + s.half_length_m * s.axis + radial);
        }
        for (int j = 0; j < segments; ++j) {
          const std::size_t a = k + 2 * j, b = k + 2 * ((j + 1) % segments);
          polys.push_back({a, b, b + 1, a + 1});
          owner.push_back(w);
        }
      }
    }, world.wall_shape(w));
  }
  out.precision(10);
  header(out, "soilcal walls");
  out << "POINTS " << points.size() << " double\n";
  for (const Vec3& p : points) out << p.x << ' ' << p.y << ' ' << p.z << '\n';
  out << "POLYGONS " << polys.size() << ' ' << 5 * polys.size() << '\n';
  for (const auto& q : polys) out << "4 " << q[0] << ' ' << q[1] << ' ' << q[2] << ' ' << q[3] << '\n';
  out << "CELL_DATA " << polys.size() << "\nSCALARS wall int 1\nLOOKUP_TABLE default\n";
  for (std::size_t o : owner) out << o << '\n';
}

}  // namespace soilcal::core
