// Triangle-mesh walls (core/walls/stl.*, core/walls/triangle_mesh.*, core/world_mesh.cpp): STL
// files in and out with their errors, and mesh contacts against the analytic walls.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/walls/stl.hpp"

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
  const std::vector<Case> cases = {
      {"degenerate.stl", ascii_facets({good, g1, g2, good, g1, "2 0 0"}), "triangle 1", "degenerate"},
      {"nan.stl", ascii_facets({good, g1, g2, good, g1, g2, good, "nan 0 0", g2}), "triangle 2", "not finite"},
      {"binary_nan.stl", binary_nan, "triangle 2", "vertex 1 is not finite"},
      {"truncated_binary.stl", binary_bytes.substr(0, 84 + 2 * 50 + 20), "triangle 2", "truncated"},
      {"truncated_ascii.stl", ascii_facets({good, g1, g2, good, g1, g2}).substr(0, 200), "triangle 1", "truncated"},
      {"not_a_number.stl", ascii_facets({good, "1 zero 0", g2}), "triangle 0", "'zero' is not a number"},
      {"keyword.stl", "solid x\n facet normal 0 0 1\n  outer lop\n", "triangle 0", "expected 'loop'"},
      {"header.stl", std::string("\x01\x02garbage", 9), "bytes", "bad header"},
      {"count.stl", binary_bytes + std::string(50, '\0') + "x", "declares 4 triangles", "bad header"},
      {"empty.stl", "solid e\nendsolid e\n", "", "no triangles"},
  };
  for (const Case& c : cases) {
    const std::string path = temp_path(c.name);
    write_file(path, c.bytes);
    const std::string msg = error_of([&] { load_stl(path); });
    std::printf("%s\n", msg.c_str());
    EXPECT_NE(msg.find(path), std::string::npos) << c.name << ": " << msg;
    EXPECT_NE(msg.find(c.triangle), std::string::npos) << c.name << ": " << msg;
    EXPECT_NE(msg.find(c.problem), std::string::npos) << c.name << ": " << msg;
  }
  EXPECT_NE(error_of([] { load_stl(temp_path("missing.stl")); }).find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace soilcal::core
