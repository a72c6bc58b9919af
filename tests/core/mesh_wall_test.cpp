// Triangle-mesh walls (core/walls/stl.*, core/walls/triangle_mesh.*, core/world_mesh.cpp): STL
// files in and out with their errors, and mesh contacts against the analytic walls.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/walls/mesh_vtk.hpp"
#include "core/walls/stl.hpp"
#include "core/walls/triangle_mesh.hpp"
#include "core/world.hpp"

namespace soilcal::core {
namespace {

std::string temp_path(const std::string& name) { return testing::TempDir() + "/soilcal_mesh_" + name; }

void write_file(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

// The message of the std::invalid_argument `f` throws ("" if none).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// A unit tetrahedron, outward normals.
std::vector<Triangle> tetrahedron() {
  const Vec3 o{0, 0, 0}, x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  return {{o, y, x}, {o, x, z}, {o, z, y}, {x, y, z}};
}

void expect_same(const std::vector<Triangle>& a, const std::vector<Triangle>& b, double tol) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    const Vec3 d[3] = {a[k].a - b[k].a, a[k].b - b[k].b, a[k].c - b[k].c};
    for (const Vec3& v : d) EXPECT_LT(norm(v), tol) << "triangle " << k;
  }
}

TEST(Stl, BinaryAndAsciiRoundTrip) {
  std::vector<Triangle> t = tetrahedron();
  for (Triangle& tri : t) tri = {tri.a * 0.1 + Vec3{0.3, -0.2, 1.1}, tri.b * 0.1, tri.c * 0.1};  // not float-exact
  const std::string bin = temp_path("round.stl"), ascii = temp_path("round_ascii.stl");
  write_stl_binary(bin, t);
  write_stl_ascii(ascii, t, "tetra");
  expect_same(load_stl(bin), t, 1e-7);    // float32 storage
  expect_same(load_stl(ascii), t, 1e-8);  // 9 significant digits
  std::ifstream in(bin, std::ios::binary | std::ios::ate);
  EXPECT_EQ(static_cast<long>(in.tellg()), 84 + 50 * 4);
}

TEST(Stl, PlacementScalesRotatesThenTranslates) {
  const std::string path = temp_path("place.stl");
  write_stl_ascii(path, tetrahedron());
  StlPlacement p;
  p.scale = 1e-3;                                            // millimetres
  p.rotation = axis_angle({0, 0, 1}, std::numbers::pi / 2);  // x -> y
  p.translation_m = {1, 2, 3};
  const std::vector<Triangle> t = load_stl(path, p);
  // vertex x = (1, 0, 0) mm of triangle 0 (its c) goes to (0, 1e-3, 0) + (1, 2, 3)
  EXPECT_NEAR(t[0].c.x, 1.0, 1e-15);
  EXPECT_NEAR(t[0].c.y, 2.001, 1e-15);
  EXPECT_NEAR(t[0].c.z, 3.0, 1e-15);
  EXPECT_NE(error_of([&] { load_stl(path, {0.0, {}, {}}); }).find("placement.scale"), std::string::npos);
}

std::string ascii_facets(const std::vector<std::string>& vertex_lines) {
  std::string s = "solid bad\n";
  for (std::size_t k = 0; k + 2 < vertex_lines.size(); k += 3)
    s += " facet normal 0 0 1\n  outer loop\n   vertex " + vertex_lines[k] + "\n   vertex " + vertex_lines[k + 1] +
         "\n   vertex " + vertex_lines[k + 2] + "\n  endloop\n endfacet\n";
  return s + "endsolid bad\n";
}

// Each bad file is refused with a message naming the file, the triangle and the problem.
TEST(Stl, BadFilesNameFileTriangleAndProblem) {
  struct Case {
    std::string name, bytes, triangle, problem;
  };
  const std::string good = "0 0 0", g1 = "1 0 0", g2 = "0 1 0";
  std::string binary_bytes;
  {
    const std::string p = temp_path("src.stl");
    write_stl_binary(p, tetrahedron());
    std::ifstream in(p, std::ios::binary);
    binary_bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::string binary_nan = binary_bytes;
  const float nan = std::nanf("");
  std::memcpy(binary_nan.data() + 84 + 2 * 50 + 12 + 12, &nan, 4);  // triangle 2, vertex b.x
  const std::string two = ascii_facets({good, g1, g2, good, g1, g2});
  const std::string cut_at_word = two.substr(0, two.rfind("endloop"));  // ends after a vertex line
  const std::vector<Case> cases = {
      {"degenerate.stl", ascii_facets({good, g1, g2, good, g1, "2 0 0"}), "triangle 1", "degenerate"},
      {"nan.stl", ascii_facets({good, g1, g2, good, g1, g2, good, "nan 0 0", g2}), "triangle 2", "not finite"},
      {"binary_nan.stl", binary_nan, "triangle 2", "vertex 1 is not finite"},
      {"truncated_binary.stl", binary_bytes.substr(0, 84 + 2 * 50 + 20), "triangle 2", "truncated"},
      {"truncated_ascii.stl", two.substr(0, 200), "triangle 1", "truncated"},
      {"truncated_ascii_word.stl", cut_at_word, "triangle 1", "truncated"},
      {"not_a_number.stl", ascii_facets({good, "1 zero 0", g2}), "triangle 0", "'zero' is not a number"},
      {"keyword.stl", "solid x\n facet normal 0 0 1\n  outer lop\n", "triangle 0", "expected 'loop'"},
      {"header.stl", std::string("\x01\x02garbage", 9), "bytes", "bad header"},
      {"count.stl", binary_bytes + std::string(50, '\0') + "x", "declares 4 triangles", "bad header"},
      {"empty.stl", "solid e\nendsolid e\n", "", "no triangles"},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    const std::string path = temp_path("bad_" + std::to_string(k) + ".stl");  // no problem words in the path
    write_file(path, c.bytes);
    const std::string msg = error_of([&] { load_stl(path); });
    std::printf("%s\n", msg.c_str());
    EXPECT_NE(msg.find(path), std::string::npos) << c.name << ": " << msg;
    EXPECT_NE(msg.find(c.triangle), std::string::npos) << c.name << ": " << msg;
    EXPECT_NE(msg.find(c.problem), std::string::npos) << c.name << ": " << msg;
  }
  EXPECT_NE(error_of([] { load_stl(temp_path("missing.stl")); }).find("cannot open"), std::string::npos);
}

// ---- mesh contacts ----

constexpr MaterialId kSoil = 0, kSteel = 1;

// Soil spheres and a steel wall, as the rigs use them.
void add_materials(World& w, double rolling_friction = 0.0) {
  w.add_material({"soil", 5e7, 0.3, 2500.0});
  w.add_material({"steel", 2e11, 0.3, 7800.0});
  w.set_pair_properties(kSoil, kSoil, {0.3, 0.5, rolling_friction});
  w.set_pair_properties(kSoil, kSteel, {0.5, 0.5, rolling_friction});
}

// The square [-l, l]^2 at height z, cut along its diagonal into two triangles (normals +z).
std::vector<Triangle> square(double l, double z = 0.0) {
  const Vec3 a{-l, -l, z}, b{l, -l, z}, c{l, l, z}, d{-l, l, z};
  return {{a, b, c}, {a, c, d}};
}

// A fan of `n` triangles around the apex (0, 0, h), rim of radius `rim` at z = 0.
std::vector<Triangle> fan(int n, double rim, double h) {
  std::vector<Triangle> t;
  for (int k = 0; k < n; ++k) {
    const double a0 = 2 * std::numbers::pi * k / n, a1 = 2 * std::numbers::pi * (k + 1) / n;
    t.push_back({{0, 0, h}, {rim * std::cos(a0), rim * std::sin(a0), 0}, {rim * std::cos(a1), rim * std::sin(a1), 0}});
  }
  return t;
}

double relative_gap(const Vec3& a, const Vec3& b) { return norm(a - b) / std::max(norm(a), 1e-300); }

constexpr double kR = 2e-3;  // sphere radius of the single-sphere tests

// A fixed (prescribed-velocity) sphere pressed 1 % of its radius into the plane z = 0 and dragged
// along x at 5 cm/s, across the diagonal of the two-triangle square at x = y = 1 mm: the mesh
// gives the analytic plane's force every step, through the stick phase and past the Coulomb
// limit (the spring is handed from one triangle to the next at the diagonal).
TEST(MeshWall, PlaneOfTwoTrianglesEqualsPlaneWallThroughStickAndSlip) {
  WorldSettings s;
  s.gravity_m_s2 = {};
  World plane(s), mesh(s);
  for (World* w : {&plane, &mesh}) {
    add_materials(*w);
    w->add_sphere({{-5e-3, 1e-3, 0.99 * kR}, kR, kSoil, {0.05, 0, 0}, {}, true});
  }
  plane.add_wall("floor", PlaneWall{{0, 0, 0}, {0, 0, 1}}, kSteel);
  const MeshId m = mesh.add_mesh("floor", square(0.02), kSteel);
  plane.initialize();
  mesh.initialize();
  double worst = 0.0;
  bool stuck_first = false, slid = false;
  const auto steps = static_cast<int>(0.2 / plane.time_step_s());  // 10 mm of travel
  for (int k = 0; k < steps; ++k) {
    ASSERT_TRUE(plane.step() && mesh.step());
    const Vec3 f = plane.force_N(0), g = mesh.force_N(0);
    worst = std::max(worst, relative_gap(f, g));
    EXPECT_LT(relative_gap(mesh.mesh_force_N(m), -g), 1e-12);
    const double ft = std::hypot(g.x, g.y), mu_fn = 0.5 * g.z;
    if (k < 5) stuck_first = stuck_first || ft < 0.9 * mu_fn;      // the spring still loading
    if (k == steps - 1) slid = std::abs(ft / mu_fn - 1.0) < 1e-9;  // at the Coulomb limit
    EXPECT_EQ(mesh.mesh_contact_count(m), 1u) << "step " << k;
  }
  std::printf("two-triangle plane vs PlaneWall, %d steps: worst |dF|/|F| = %.2e\n", steps, worst);
  EXPECT_LT(worst, 1e-9);
  EXPECT_TRUE(stuck_first);
  EXPECT_TRUE(slid);
}

// A free sphere rolling under gravity across the shared diagonal of two coplanar triangles:
// its normal force never jumps (it follows the plane wall's step by step) and there is one
// contact throughout.
TEST(MeshWall, RollingAcrossASharedEdgeFeelsNoJump) {
  World plane, mesh;
  for (World* w : {&plane, &mesh}) {
    add_materials(*w, 0.1);
    w->add_sphere({{-4e-3, 2e-3, kR}, kR, kSoil, {0.1, 0, 0}, {0, 0.1 / kR, 0}});
  }
  plane.add_wall("floor", PlaneWall{{0, 0, 0}, {0, 0, 1}}, kSteel);
  const MeshId m = mesh.add_mesh("floor", square(0.02), kSteel);
  plane.initialize();
  mesh.initialize();
  const double weight = plane.mass_kg(0) * 9.81;
  double worst = 0.0, largest_jump = 0.0, last_fz = 0.0;
  const auto steps = static_cast<int>(0.1 / plane.time_step_s());
  for (int k = 0; k < steps; ++k) {
    ASSERT_TRUE(plane.step() && mesh.step());
    worst = std::max(worst, norm(plane.force_N(0) - mesh.force_N(0)) / weight);
    const double fz = -mesh.mesh_force_N(m).z;
    if (k > steps / 10) largest_jump = std::max(largest_jump, std::abs(fz - last_fz) / weight);
    last_fz = fz;
    ASSERT_LE(mesh.mesh_contact_count(m), 1u) << "step " << k;
  }
  EXPECT_GT(mesh.position_m(0).x, 2e-3);  // it did cross the diagonal (x = y = 2 mm)
  std::printf("rolling across the edge: worst |F_mesh - F_plane| / mg = %.2e, largest step change %.2e mg\n", worst,
              largest_jump);
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(largest_jump, 1e-3);
}

// The same across every contact model of the engine: Hertz or JKR (with soil-steel adhesion),
// no rolling resistance, constant torque or EPSD; the mesh is the plane wall step by step.
TEST(MeshWall, EveryContactModelMatchesThePlaneWall) {
  for (const NormalModel normal : {NormalModel::hertz, NormalModel::jkr})
    for (const RollingModel rolling : {RollingModel::none, RollingModel::constant_torque, RollingModel::epsd}) {
      WorldSettings s;
      s.models.normal = normal;
      s.models.rolling = rolling;
      World plane(s), mesh(s);
      for (World* w : {&plane, &mesh}) {
        w->add_material({"soil", 5e7, 0.3, 2500.0});
        w->add_material({"steel", 2e11, 0.3, 7800.0});
        w->set_pair_properties(kSoil, kSoil, {0.3, 0.5, 0.1, 0.2, 0.3});
        w->set_pair_properties(kSoil, kSteel, {0.5, 0.5, 0.2, 0.1, 0.3});
        w->add_sphere({{1.2e-3, 2e-3, kR}, kR, kSoil, {0.2, 0, 0}, {0, 0.1 / kR, 0}});
      }
      plane.add_wall("floor", PlaneWall{{0, 0, 0}, {0, 0, 1}}, kSteel);
      mesh.add_mesh("floor", square(0.02), kSteel);
      plane.initialize();
      mesh.initialize();
      const double weight = plane.mass_kg(0) * 9.81;
      double worst = 0.0;
      for (int k = 0; k < 6000; ++k) {
        ASSERT_TRUE(plane.step() && mesh.step());
        worst = std::max(worst, norm(plane.force_N(0) - mesh.force_N(0)) / weight);
        worst = std::max(worst, norm(plane.angular_velocity_rad_s(0) - mesh.angular_velocity_rad_s(0)) * kR / 0.2);
      }
      EXPECT_GT(mesh.position_m(0).x, 2e-3);  // crossed the diagonal
      EXPECT_LT(worst, 1e-9) << "normal " << int(normal) << " rolling " << int(rolling);
    }
}

// The overlap-driven normal force of a fixed sphere at `centre` against a mesh, with its count.
struct Pressed {
  Vec3 force_N{};
  std::size_t contacts = 0;
};
Pressed press(const std::vector<Triangle>& triangles, const Vec3& centre) {
  WorldSettings s;
  s.gravity_m_s2 = {};
  World w(s);
  add_materials(w);
  w.add_sphere({centre, kR, kSoil, {}, {}, true});
  const MeshId m = w.add_mesh("mesh", triangles, kSteel);
  w.initialize();
  return {w.force_N(0), w.mesh_contact_count(m)};
}
Vec3 plane_force(double overlap_m, const Vec3& normal) {
  WorldSettings s;
  s.gravity_m_s2 = {};
  World w(s);
  add_materials(w);
  w.add_sphere({normal * (kR - overlap_m), kR, kSoil, {}, {}, true});
  w.add_wall("plane", PlaneWall{{0, 0, 0}, normal}, kSteel);
  w.initialize();
  return w.force_N(0);
}

// At the shared vertex of a fan every triangle reports the same closest point: one contact,
// the plane's force, whether the fan is flat or a convex cone's apex. In a valley (two faces
// meeting in a concave edge) both faces push: two contacts, the sum of the two planes.
TEST(MeshWall, SharedVertexOfAFanIsCountedOnceAndAValleyTwice) {
  const double overlap = 0.01 * kR;
  const Pressed flat = press(fan(6, 0.01, 0.0), {0, 0, kR - overlap});
  EXPECT_EQ(flat.contacts, 1u);
  EXPECT_LT(relative_gap(flat.force_N, plane_force(overlap, {0, 0, 1})), 1e-12);
  const double apex = 3e-3;
  const Pressed cone = press(fan(6, 0.01, apex), {0, 0, apex + kR - overlap});
  EXPECT_EQ(cone.contacts, 1u);
  EXPECT_LT(relative_gap(cone.force_N, plane_force(overlap, {0, 0, 1})), 1e-12);
  // sphere a little off the apex, over one face's edge region: still one contact
  const Pressed off = press(fan(6, 0.01, apex), {1e-5, 2e-6, apex + kR - overlap});
  EXPECT_EQ(off.contacts, 1u);
  // valley: faces z = |x| tan 30 deg, cut into two triangles each (so also shared diagonals)
  const double t = std::tan(std::numbers::pi / 6), l = 0.01;
  const Vec3 a{0, -l, 0}, b{0, l, 0}, c{l, l, l * t}, d{l, -l, l * t}, e{-l, l, l * t}, f{-l, -l, l * t};
  const std::vector<Triangle> valley = {{a, d, c}, {a, c, b}, {a, b, e}, {a, e, f}};
  const Vec3 n_right = Vec3{-std::sin(std::numbers::pi / 6), 0, std::cos(std::numbers::pi / 6)};
  const Vec3 n_left = Vec3{-n_right.x, 0, n_right.z};
  const double h = (kR - overlap) / n_right.z;  // centre height at distance kR - overlap from both faces
  const Pressed v = press(valley, {0, 1e-3, h});
  EXPECT_EQ(v.contacts, 2u);
  const Vec3 sum = plane_force(overlap, n_right) + plane_force(overlap, n_left);
  EXPECT_LT(relative_gap(v.force_N, sum), 1e-9);
}

// A mesh that translates, or turns about its reference point, drags a fixed sphere as an
// analytic plane with the contact point's velocity does; the mesh's torque is the lever arm
// times the reaction.
TEST(MeshWall, PrescribedTranslationAndRotation) {
  WorldSettings s;
  s.gravity_m_s2 = {};
  const double rho = 4e-3, omega = 5.0;  // contact point 4 mm from the axis: 2 cm/s
  World plane(s), moving(s), turning(s);
  for (World* w : {&plane, &moving, &turning}) {
    add_materials(*w);
    w->add_sphere({{0, -rho, 0.99 * kR}, kR, kSoil, {}, {}, true});
  }
  plane.add_wall("floor", PlaneWall{{0, 0, 0}, {0, 0, 1}}, kSteel, {rho * omega, 0, 0});
  const MeshId a = moving.add_mesh("floor", square(0.02), kSteel, {{rho * omega, 0, 0}, {}});
  const MeshId b = turning.add_mesh("floor", square(0.02), kSteel, {{}, {0, 0, omega}}, Vec3{0, 0, 0});
  for (World* w : {&plane, &moving, &turning}) w->initialize();
  double worst = 0.0;
  // in the turning mesh's frame the contact point circles from -90 deg past the diagonal at -135 deg
  for (int k = 0; k < 20000; ++k) {
    ASSERT_TRUE(plane.step() && moving.step() && turning.step());
    const Vec3 f = plane.force_N(0);
    worst = std::max({worst, relative_gap(f, moving.force_N(0)), relative_gap(f, turning.force_N(0))});
    EXPECT_NEAR(turning.mesh_torque_Nm(b).z, -rho * turning.force_N(0).x, 1e-12 * norm(f) * rho);
  }
  EXPECT_GT(turning.time_s() * omega, std::numbers::pi / 4);
  EXPECT_GT(std::abs(plane.force_N(0).x), 0.4 * plane.force_N(0).z);  // dragged to the Coulomb limit
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(relative_gap(moving.mesh_force_N(a), -moving.force_N(0)), 1e-12);
  // where the mesh is now, as ParaView reads it: the turned square's corner
  const std::vector<Triangle> now = turning.mesh_triangles_m(b);
  const double angle = omega * turning.time_s();
  EXPECT_NEAR(now[0].a.x, 0.02 * (std::sin(angle) - std::cos(angle)), 1e-12);
  std::ostringstream vtk;
  write_meshes_vtk(vtk, turning);
  EXPECT_NE(vtk.str().find("POLYGONS 2 8\n3 0 1 2\n3 3 4 5\n"), std::string::npos);
  EXPECT_NE(vtk.str().find("SCALARS mesh int 1"), std::string::npos);
}

// The bins return every triangle within reach (the candidate search relies on it).
TEST(MeshWall, BinsFindEveryTriangleInReach) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.05, 0.05), small(-0.004, 0.004);
  std::vector<Triangle> soup;
  for (int k = 0; k < 2000; ++k) {
    const Vec3 c{u(rng), u(rng), u(rng)};
    soup.push_back({c + Vec3{small(rng), small(rng), small(rng)}, c + Vec3{small(rng), small(rng), small(rng)},
                    c + Vec3{small(rng), small(rng), small(rng)}});
  }
  TriangleMesh mesh(soup);
  mesh.bin(0.006);
  std::vector<std::uint32_t> near;
  std::size_t found = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Vec3 p{1.2 * u(rng), 1.2 * u(rng), 1.2 * u(rng)};
    const double reach = 0.003;
    near.clear();
    mesh.near(p, reach, near);
    for (std::size_t k = 0; k < soup.size(); ++k) {
      if (norm(mesh.closest(k, p).point - p) >= reach) continue;
      ++found;
      EXPECT_TRUE(std::binary_search(near.begin(), near.end(), static_cast<std::uint32_t>(k))) << trial;
    }
    EXPECT_LT(near.size(), soup.size() / 10);  // the bins do cut the search
  }
  EXPECT_GT(found, 20u);
}

struct Settled {
  double mean_z_m = 0.0, top_z_m = 0.0;
  bool contained = true;
};

// 125 spheres dropped from a jittered lattice into a 21 mm square box and settled for 0.4 s.
Settled settle_in_box(bool mesh, std::uint64_t seed) {
  World w;
  add_materials(w, 0.1);
  const Vec3 lo{0, 0, 0}, hi{0.021, 0.021, 0.06};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-2e-4, 2e-4);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k)
        w.add_sphere(
            {{2.5e-3 + 4e-3 * i + jitter(rng), 2.5e-3 + 4e-3 * j + jitter(rng), 3e-3 + 4.5e-3 * k}, kR, kSoil});
  if (mesh) w.add_mesh("box", box_triangles(lo, hi), kSteel);
  else w.add_open_box("box", lo, hi, kSteel);
  w.initialize();
  EXPECT_TRUE(w.advance(0.4));
  Settled s;
  for (ParticleId p = 0; p < w.particle_count(); ++p) {
    const Vec3 x = w.position_m(p);
    s.mean_z_m += x.z / static_cast<double>(w.particle_count());
    s.top_z_m = std::max(s.top_z_m, x.z);
    s.contained = s.contained && x.x > lo.x && x.x < hi.x && x.y > lo.y && x.y < hi.y && x.z > lo.z;
  }
  return s;
}

// A closed box of 12 triangles holds a packing as the five analytic rectangles of
// add_open_box do: the same contacts on the faces, and in the corners two or three faces.
// The runs differ in rounding only, which the packing's chaos amplifies; the tolerance is
// set by the spread of the rectangle box over a different jitter seed (measured: see the
// printout), which the mesh box must match within twice that spread plus 2 % of a radius.
TEST(MeshWall, ClosedMeshBoxHoldsAPackingLikeTheOpenBox) {
  const Settled open = settle_in_box(false, 1), other_seed = settle_in_box(false, 2), mesh = settle_in_box(true, 1);
  const double spread = std::abs(open.mean_z_m - other_seed.mean_z_m);
  std::printf("box packing, mean z: rectangles %.4f mm (seed 2: %.4f mm), mesh %.4f mm; top %.4f / %.4f mm\n",
              1e3 * open.mean_z_m, 1e3 * other_seed.mean_z_m, 1e3 * mesh.mean_z_m, 1e3 * open.top_z_m,
              1e3 * mesh.top_z_m);
  EXPECT_TRUE(open.contained && mesh.contained);
  EXPECT_LT(std::abs(mesh.mean_z_m - open.mean_z_m), 2.0 * spread + 0.02 * kR);
  EXPECT_LT(std::abs(mesh.top_z_m - open.top_z_m), 0.5 * kR);
  EXPECT_LT(mesh.top_z_m, 25e-3);  // settled: five layers of 4 mm spheres, not still in the air
}

}  // namespace
}  // namespace soilcal::core
