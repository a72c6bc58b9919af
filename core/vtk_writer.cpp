#include "core/vtk_writer.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <system_error>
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

// The walls as quads: 4 point indices each and the wall each quad belongs to.
struct WallMesh {
  std::vector<Vec3> points;
  std::vector<std::array<std::size_t, 4>> quads;
  std::vector<std::size_t> owner;
};

WallMesh wall_mesh(const World& world, double plane_half_size_m, int segments) {
  WallMesh m;
  auto quad = [&](const Vec3& c, const Vec3& u, const Vec3& v, std::size_t wall) {
    const std::size_t k = m.points.size();
    m.points.insert(m.points.end(), {c - u - v, c + u - v, c + u + v, c - u + v});
    m.quads.push_back({k, k + 1, k + 2, k + 3});
    m.owner.push_back(wall);
  };
  for (WallId w = 0; w < world.wall_count(); ++w) {
    std::visit(
        [&](const auto& s) {
          using S = std::decay_t<decltype(s)>;
          if constexpr (std::is_same_v<S, PlaneWall>) {
            const Vec3 u = perpendicular(s.normal), v = cross(s.normal, u);
            quad(s.point_m, plane_half_size_m * u, plane_half_size_m * v, w);
          } else if constexpr (std::is_same_v<S, RectangleWall>) {
            quad(s.center_m, s.half_length_u_m * s.axis_u, s.half_length_v_m * cross(s.normal, s.axis_u), w);
          } else {
            const Vec3 u = perpendicular(s.axis), v = cross(s.axis, u);
            const std::size_t k = m.points.size();
            for (int j = 0; j < segments; ++j) {
              const double a = 2.0 * std::numbers::pi * j / segments;
              const Vec3 radial = s.radius_m * (std::cos(a) * u + std::sin(a) * v);
              m.points.push_back(s.center_m - s.half_length_m * s.axis + radial);
              m.points.push_back(s.center_m + s.half_length_m * s.axis + radial);
            }
            for (int j = 0; j < segments; ++j) {
              const std::size_t a = k + 2 * j, b = k + 2 * ((j + 1) % segments);
              m.quads.push_back({a, b, b + 1, a + 1});
              m.owner.push_back(w);
            }
          }
        },
        world.wall_shape(w));
  }
  return m;
}

// ---- XML (.vtu) pieces: ASCII data arrays, readable in any text editor and by ParaView ----

template <class F>
void data_array(std::ostream& out, const char* type, const char* name, int components, std::size_t n, F value) {
  out << "<DataArray type=\"" << type << "\"";
  if (name) out << " Name=\"" << name << "\"";
  if (components > 1) out << " NumberOfComponents=\"" << components << "\"";
  out << " format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) value(out, i);
  out << "</DataArray>\n";
}

void vec3_line(std::ostream& out, const Vec3& v) { out << v.x << ' ' << v.y << ' ' << v.z << '\n'; }

void vtu_begin(std::ostream& out, std::size_t points, std::size_t cells) {
  out.precision(10);
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "<UnstructuredGrid>\n<Piece NumberOfPoints=\"" << points << "\" NumberOfCells=\"" << cells << "\">\n";
}

// cells of `size` consecutive point indices each (vertex: 1, quad: 4), VTK cell type `type`
template <class F>
void vtu_cells(std::ostream& out, std::size_t cells, int size, int type, F connectivity) {
  out << "<Cells>\n";
  data_array(out, "Int64", "connectivity", 1, cells, connectivity);
  data_array(out, "Int64", "offsets", 1, cells, [&](std::ostream& o, std::size_t i) { o << size * (i + 1) << '\n'; });
  data_array(out, "UInt8", "types", 1, cells, [&](std::ostream& o, std::size_t) { o << type << '\n'; });
  out << "</Cells>\n";
}

void vtu_end(std::ostream& out) { out << "</Piece>\n</UnstructuredGrid>\n</VTKFile>\n"; }

constexpr int kVtkVertex = 1, kVtkQuad = 9;

void write_file(const std::filesystem::path& path, const auto& writer) {
  std::ofstream out(path);
  if (out) writer(out);
  out.close();
  if (!out) throw std::runtime_error("cannot write '" + path.string() + "'");
}

}  // namespace

void write_particles_vtk(std::ostream& out, const World& world) {
  const std::size_t n = world.particle_count();
  out.precision(10);
  header(out, "soilcal particles");
  out << "POINTS " << n << " double\n";
  for (ParticleId i = 0; i < n; ++i) vec3_line(out, world.position_m(i));
  out << "VERTICES " << n << ' ' << 2 * n << '\n';
  for (std::size_t i = 0; i < n; ++i) out << "1 " << i << '\n';
  out << "POINT_DATA " << n << "\nSCALARS radius_m double 1\nLOOKUP_TABLE default\n";
  for (ParticleId i = 0; i < n; ++i) out << world.radius_m(i) << '\n';
  out << "VECTORS velocity_m_s double\n";
  for (ParticleId i = 0; i < n; ++i) vec3_line(out, world.velocity_m_s(i));
  out << "SCALARS id int 1\nLOOKUP_TABLE default\n";
  for (ParticleId i = 0; i < n; ++i) out << i << '\n';
  out << "SCALARS clump_id int 1\nLOOKUP_TABLE default\n";
  for (ParticleId i = 0; i < n; ++i) {
    const auto c = world.clump_of(i);
    out << (c ? static_cast<long>(*c) : -1L) << '\n';
  }
}

void write_walls_vtk(std::ostream& out, const World& world, double plane_half_size_m, int segments) {
  const WallMesh m = wall_mesh(world, plane_half_size_m, segments);
  out.precision(10);
  header(out, "soilcal walls");
  out << "POINTS " << m.points.size() << " double\n";
  for (const Vec3& p : m.points) vec3_line(out, p);
  out << "POLYGONS " << m.quads.size() << ' ' << 5 * m.quads.size() << '\n';
  for (const auto& q : m.quads) out << "4 " << q[0] << ' ' << q[1] << ' ' << q[2] << ' ' << q[3] << '\n';
  out << "CELL_DATA " << m.quads.size() << "\nSCALARS wall int 1\nLOOKUP_TABLE default\n";
  for (std::size_t o : m.owner) out << o << '\n';
}

void write_particles_vtu(std::ostream& out, const World& world) {
  const std::size_t n = world.particle_count();
  vtu_begin(out, n, n);
  out << "<PointData Scalars=\"radius_m\" Vectors=\"velocity_m_s\">\n";
  data_array(out, "Float64", "radius_m", 1, n, [&](std::ostream& o, std::size_t i) { o << world.radius_m(i) << '\n'; });
  data_array(out, "Float64", "velocity_m_s", 3, n,
             [&](std::ostream& o, std::size_t i) { vec3_line(o, world.velocity_m_s(i)); });
  data_array(out, "Float64", "force_N", 3, n, [&](std::ostream& o, std::size_t i) { vec3_line(o, world.force_N(i)); });
  data_array(out, "Int64", "id", 1, n, [&](std::ostream& o, std::size_t i) { o << i << '\n'; });
  data_array(out, "Int64", "clump_id", 1, n, [&](std::ostream& o, std::size_t i) {
    const auto c = world.clump_of(i);
    o << (c ? static_cast<long>(*c) : -1L) << '\n';
  });
  out << "</PointData>\n<Points>\n";
  data_array(out, "Float64", nullptr, 3, n, [&](std::ostream& o, std::size_t i) { vec3_line(o, world.position_m(i)); });
  out << "</Points>\n";
  vtu_cells(out, n, 1, kVtkVertex, [](std::ostream& o, std::size_t i) { o << i << '\n'; });
  vtu_end(out);
}

void write_walls_vtu(std::ostream& out, const World& world, double plane_half_size_m, int segments) {
  const WallMesh m = wall_mesh(world, plane_half_size_m, segments);
  vtu_begin(out, m.points.size(), m.quads.size());
  out << "<CellData Scalars=\"wall\">\n";
  data_array(out, "Int64", "wall", 1, m.owner.size(), [&](std::ostream& o, std::size_t i) { o << m.owner[i] << '\n'; });
  out << "</CellData>\n<Points>\n";
  data_array(out, "Float64", nullptr, 3, m.points.size(),
             [&](std::ostream& o, std::size_t i) { vec3_line(o, m.points[i]); });
  out << "</Points>\n";
  vtu_cells(out, m.quads.size(), 4, kVtkQuad, [&](std::ostream& o, std::size_t i) {
    const auto& q = m.quads[i];
    o << q[0] << ' ' << q[1] << ' ' << q[2] << ' ' << q[3] << '\n';
  });
  vtu_end(out);
}

void write_pvd(std::ostream& out, const std::vector<PvdEntry>& entries) {
  out.precision(12);
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
         "byte_order=\"LittleEndian\">\n<Collection>\n";
  for (const PvdEntry& e : entries)
    out << "<DataSet timestep=\"" << e.time_s << "\" group=\"\" part=\"0\" file=\"" << e.file << "\"/>\n";
  out << "</Collection>\n</VTKFile>\n";
}

VtkSeries::VtkSeries(std::filesystem::path dir, std::string stem) : dir_(std::move(dir)), stem_(std::move(stem)) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec || !std::filesystem::is_directory(dir_))
    throw std::runtime_error("cannot create the directory '" + dir_.string() + "'" + (ec ? ": " + ec.message() : ""));
}

void VtkSeries::write(const World& world) {
  if (!particle_frames_.empty() && world.steps() == last_step_) return;
  last_step_ = world.steps();
  char number[16];
  std::snprintf(number, sizeof number, "_%05zu.vtu", particle_frames_.size());
  const std::string particles = stem_ + "_particles" + number, walls = stem_ + "_walls" + number;
  write_file(dir_ / particles, [&](std::ostream& o) { write_particles_vtu(o, world); });
  write_file(dir_ / walls, [&](std::ostream& o) { write_walls_vtu(o, world); });
  particle_frames_.push_back({world.time_s(), particles});
  wall_frames_.push_back({world.time_s(), walls});
  write_file(particles_pvd(), [&](std::ostream& o) { write_pvd(o, particle_frames_); });
  write_file(walls_pvd(), [&](std::ostream& o) { write_pvd(o, wall_frames_); });
}

}  // namespace soilcal::core
