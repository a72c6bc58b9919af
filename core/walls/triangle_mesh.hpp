#pragma once
/// A rigid triangle-mesh wall in its own (body) frame: the triangles, their welded topology
/// (vertex and edge ids shared by neighbouring triangles), a uniform bin grid over the mesh's
/// box, the closest feature of a triangle to a sphere centre (Ericson 2005, Real-Time Collision
/// Detection, Sec. 5.1.5) and the rule that keeps one contact per touched surface patch.
/// The World moves the frame (core/world_mesh.cpp); nothing here depends on the pose.

#include <cstdint>
#include <vector>

#include "core/walls/stl.hpp"
#include "core/walls/wall.hpp"

namespace soilcal::core {

/// Where on a triangle its closest point lies: the face, edge k (0: ab, 1: bc, 2: ca) or
/// vertex k (0: a, 1: b, 2: c).
enum class FeatureKind : std::uint8_t { face, edge, vertex };

struct TrianglePoint {
  Vec3 point{};
  FeatureKind kind = FeatureKind::face;
  std::uint8_t index = 0;  ///< edge or vertex number within the triangle
};

/// Closest point of triangle abc to p by Voronoi regions (Ericson 2005, Sec. 5.1.5,
/// ClosestPtPointTriangle), with the region it falls in.
inline TrianglePoint closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {a, FeatureKind::vertex, 0};
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return {b, FeatureKind::vertex, 1};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return {a + (d1 / (d1 - d3)) * ab, FeatureKind::edge, 0};
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return {c, FeatureKind::vertex, 2};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return {a + (d2 / (d2 - d6)) * ac, FeatureKind::edge, 2};
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0)
    return {b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b), FeatureKind::edge, 1};
  const double denom = 1.0 / (va + vb + vc);
  return {a + (vb * denom) * ab + (vc * denom) * ac, FeatureKind::face, 0};
}

/// One triangle of a mesh within reach of a sphere centre (body frame), input to select_contacts.
struct MeshTouch {
  std::uint32_t triangle = 0;
  TrianglePoint closest{};
  double distance_m = 0.0;  ///< centre to closest point
  std::uint32_t tag = 0;    ///< the caller's (its history entry)
  bool keep = false;        ///< set by select_contacts
};

/// The closed box [lo, hi] as triangles, each face cut into cuts x cuts squares of two
/// (normals outward). A tool part, a bin, a test fixture.
std::vector<Triangle> box_triangles(const Vec3& lo_m, const Vec3& hi_m, int cuts = 1);

class TriangleMesh {
 public:
  TriangleMesh() = default;
  /// `triangles` in the body frame; vertices with identical coordinates are welded.
  explicit TriangleMesh(std::vector<Triangle> triangles);

  [[nodiscard]] std::size_t size() const { return triangles_.size(); }
  [[nodiscard]] const Triangle& triangle(std::size_t k) const { return triangles_[k]; }
  [[nodiscard]] const std::vector<Triangle>& triangles() const { return triangles_; }
  [[nodiscard]] std::size_t vertex_count() const { return vertex_count_; }
  [[nodiscard]] std::size_t edge_count() const { return edge_vertices_.size() / 2; }
  /// Largest distance of a vertex from the body-frame origin (bounds a rotating mesh's speed).
  [[nodiscard]] double bounding_radius_m() const { return bounding_radius_m_; }
  [[nodiscard]] const WallBounds& bounds() const { return bounds_; }

  [[nodiscard]] TrianglePoint closest(std::size_t k, const Vec3& p) const {
    const Triangle& t = triangles_[k];
    return closest_on_triangle(p, t.a, t.b, t.c);
  }

  /// Bins the triangles into cubic cells of at least `cell_size_m` (grown to keep the grid
  /// under ~2^20 cells); a triangle goes into every cell its box overlaps.
  void bin(double cell_size_m);
  [[nodiscard]] bool binned() const { return cell_size_m_ > 0.0; }
  [[nodiscard]] double cell_size_m() const { return cell_size_m_; }
  /// Appends to `out` (sorted, each once) the triangles binned in the cells that overlap the
  /// cube of half-side `reach_m` around p; requires bin().
  void near(const Vec3& p, double reach_m, std::vector<std::uint32_t>& out) const;

  /// The closest-feature rule: marks `keep` on the touches that are separate contacts.
  /// Face touches are kept; an edge touch is dropped when a kept face touch's triangle has that
  /// edge; a vertex touch when a kept face's triangle or a kept edge has that vertex; and any
  /// touch whose closest point equals a kept one's (two triangles reporting the one point of a
  /// shared edge or vertex). So a sphere on a flat patch gets one contact however the patch is
  /// cut into triangles, and one at a convex edge or corner gets one too.
  void select_contacts(std::vector<MeshTouch>& touches) const;

 private:
  std::vector<Triangle> triangles_;
  std::vector<std::uint32_t> corner_vertex_;  ///< 3 per triangle: welded vertex ids of a, b, c
  std::vector<std::uint32_t> edge_id_;        ///< 3 per triangle: edge ids of ab, bc, ca
  std::vector<std::uint32_t> edge_vertices_;  ///< 2 per edge
  std::size_t vertex_count_ = 0;
  double bounding_radius_m_ = 0.0;
  double point_tolerance_m_ = 0.0;  ///< two closest points closer than this are one point
  WallBounds bounds_{};
  double cell_size_m_ = 0.0;
  int dims_[3] = {0, 0, 0};
  std::vector<std::uint32_t> cell_start_, cell_triangles_;  ///< CSR: cell -> triangles
};

}  // namespace soilcal::core
