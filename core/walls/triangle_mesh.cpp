// TriangleMesh: welding, the bin grid and the closest-feature rule.
#include "core/walls/triangle_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>
#include <utility>

namespace soilcal::core {

std::vector<Triangle> box_triangles(const Vec3& lo, const Vec3& hi, int cuts) {
  std::vector<Triangle> t;
  const double step = 1.0 / cuts;
  // one face from corner o spanned by u and v, normal u x v
  auto face = [&](const Vec3& o, const Vec3& u, const Vec3& v) {
    for (int i = 0; i < cuts; ++i)
      for (int j = 0; j < cuts; ++j) {
        const Vec3 a = o + (i * step) * u + (j * step) * v, b = a + step * u, c = b + step * v, d = a + step * v;
        t.push_back({a, b, c});
        t.push_back({a, c, d});
      }
  };
  const Vec3 e = hi - lo, ex{e.x, 0, 0}, ey{0, e.y, 0}, ez{0, 0, e.z};
  face(lo, ey, ex);       // bottom, -z
  face(lo + ez, ex, ey);  // top, +z
  face(lo, ex, ez);       // -y
  face(lo + ey, ez, ex);  // +y
  face(lo, ez, ey);       // -x
  face(lo + ex, ey, ez);  // +x
  return t;
}

TriangleMesh::TriangleMesh(std::vector<Triangle> triangles) : triangles_(std::move(triangles)) {
  // weld: STL repeats a shared vertex with the same coordinates in each triangle
  std::map<std::tuple<double, double, double>, std::uint32_t> vertex_of;
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> edge_of;
  constexpr double inf = std::numeric_limits<double>::infinity();
  bounds_ = {{inf, inf, inf}, {-inf, -inf, -inf}};
  for (const Triangle& t : triangles_) {
    std::uint32_t v[3];
    const Vec3* corner[3] = {&t.a, &t.b, &t.c};
    for (int i = 0; i < 3; ++i) {
      const Vec3& x = *corner[i];
      v[i] = vertex_of.try_emplace({x.x, x.y, x.z}, static_cast<std::uint32_t>(vertex_of.size())).first->second;
      corner_vertex_.push_back(v[i]);
      bounding_radius_m_ = std::max(bounding_radius_m_, norm(x));
      bounds_.lo_m = {std::min(bounds_.lo_m.x, x.x), std::min(bounds_.lo_m.y, x.y), std::min(bounds_.lo_m.z, x.z)};
      bounds_.hi_m = {std::max(bounds_.hi_m.x, x.x), std::max(bounds_.hi_m.y, x.y), std::max(bounds_.hi_m.z, x.z)};
    }
    for (int i = 0; i < 3; ++i) {
      const auto key = std::minmax(v[i], v[(i + 1) % 3]);
      const auto [it, fresh] = edge_of.try_emplace(key, static_cast<std::uint32_t>(edge_of.size()));
      if (fresh) {
        edge_vertices_.push_back(key.first);
        edge_vertices_.push_back(key.second);
      }
      edge_id_.push_back(it->second);
    }
  }
  vertex_count_ = vertex_of.size();
  point_tolerance_m_ = 1e-9 * norm(bounds_.hi_m - bounds_.lo_m);
}

void TriangleMesh::bin(double cell_size_m) {
  const Vec3 extent = bounds_.hi_m - bounds_.lo_m;
  double h = cell_size_m;
  auto cells_along = [&](double e) { return std::max(1, static_cast<int>(std::ceil(e / h))); };
  while (static_cast<double>(cells_along(extent.x)) * cells_along(extent.y) * cells_along(extent.z) > (1 << 20))
    h *= 1.25;
  cell_size_m_ = h;
  dims_[0] = cells_along(extent.x);
  dims_[1] = cells_along(extent.y);
  dims_[2] = cells_along(extent.z);
  const std::size_t n_cells = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
  // two passes over the triangles' cell boxes: count, then fill (CSR)
  auto for_cells_of = [&](const Triangle& t, auto&& f) {
    const Vec3 lo{std::min({t.a.x, t.b.x, t.c.x}), std::min({t.a.y, t.b.y, t.c.y}), std::min({t.a.z, t.b.z, t.c.z})};
    const Vec3 hi{std::max({t.a.x, t.b.x, t.c.x}), std::max({t.a.y, t.b.y, t.c.y}), std::max({t.a.z, t.b.z, t.c.z})};
    int c_lo[3], c_hi[3];
    const double l[3] = {lo.x - bounds_.lo_m.x, lo.y - bounds_.lo_m.y, lo.z - bounds_.lo_m.z};
    const double u[3] = {hi.x - bounds_.lo_m.x, hi.y - bounds_.lo_m.y, hi.z - bounds_.lo_m.z};
    for (int k = 0; k < 3; ++k) {
      c_lo[k] = std::clamp(static_cast<int>(std::floor(l[k] / h)), 0, dims_[k] - 1);
      c_hi[k] = std::clamp(static_cast<int>(std::floor(u[k] / h)), 0, dims_[k] - 1);
    }
    for (int z = c_lo[2]; z <= c_hi[2]; ++z)
      for (int y = c_lo[1]; y <= c_hi[1]; ++y)
        for (int x = c_lo[0]; x <= c_hi[0]; ++x) f((static_cast<std::size_t>(z) * dims_[1] + y) * dims_[0] + x);
  };
  cell_start_.assign(n_cells + 1, 0);
  for (const Triangle& t : triangles_) for_cells_of(t, [&](std::size_t c) { ++cell_start_[c + 1]; });
  for (std::size_t c = 0; c < n_cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_triangles_.assign(cell_start_[n_cells], 0);
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t k = 0; k < triangles_.size(); ++k)
    for_cells_of(triangles_[k], [&](std::size_t c) { cell_triangles_[fill[c]++] = static_cast<std::uint32_t>(k); });
}

void TriangleMesh::near(const Vec3& p, double reach_m, std::vector<std::uint32_t>& out) const {
  const double h = cell_size_m_;
  const double lo[3] = {p.x - reach_m - bounds_.lo_m.x, p.y - reach_m - bounds_.lo_m.y, p.z - reach_m - bounds_.lo_m.z};
  const double hi[3] = {p.x + reach_m - bounds_.lo_m.x, p.y + reach_m - bounds_.lo_m.y, p.z + reach_m - bounds_.lo_m.z};
  int c_lo[3], c_hi[3];
  for (int k = 0; k < 3; ++k) {
    if (hi[k] < 0.0 || lo[k] > dims_[k] * h) return;  // the cube misses the mesh's box
    c_lo[k] = std::clamp(static_cast<int>(std::floor(lo[k] / h)), 0, dims_[k] - 1);
    c_hi[k] = std::clamp(static_cast<int>(std::floor(hi[k] / h)), 0, dims_[k] - 1);
  }
  const std::size_t first = out.size();
  for (int z = c_lo[2]; z <= c_hi[2]; ++z)
    for (int y = c_lo[1]; y <= c_hi[1]; ++y)
      for (int x = c_lo[0]; x <= c_hi[0]; ++x) {
        const std::size_t c = (static_cast<std::size_t>(z) * dims_[1] + y) * dims_[0] + x;
        out.insert(out.end(), cell_triangles_.begin() + cell_start_[c], cell_triangles_.begin() + cell_start_[c + 1]);
      }
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
  out.erase(std::unique(out.begin() + static_cast<std::ptrdiff_t>(first), out.end()), out.end());
}

// Faces first, then edges, then vertices, each checked against what is already kept (the
// priority of Kremmer & Favier 2001 and of LIGGGHTS' mesh contact: an edge or vertex contact
// only where no face of that feature is touched).
void TriangleMesh::select_contacts(std::vector<MeshTouch>& touches) const {
  const double tol2 = point_tolerance_m_ * point_tolerance_m_;
  auto same_point_kept = [&](const MeshTouch& t) {
    for (const MeshTouch& k : touches)
      if (k.keep && norm_squared(k.closest.point - t.closest.point) <= tol2) return true;
    return false;
  };
  auto face_has = [&](const std::vector<std::uint32_t>& ids, std::uint32_t id) {
    for (const MeshTouch& k : touches)
      if (k.keep && k.closest.kind == FeatureKind::face)
        for (int i = 0; i < 3; ++i)
          if (ids[3 * k.triangle + i] == id) return true;
    return false;
  };
  auto kept_edge_has_vertex = [&](std::uint32_t v) {
    for (const MeshTouch& k : touches)
      if (k.keep && k.closest.kind == FeatureKind::edge) {
        const std::uint32_t e = edge_id_[3 * k.triangle + k.closest.index];
        if (edge_vertices_[2 * e] == v || edge_vertices_[2 * e + 1] == v) return true;
      }
    return false;
  };
  for (MeshTouch& t : touches) t.keep = false;
  for (FeatureKind kind : {FeatureKind::face, FeatureKind::edge, FeatureKind::vertex})
    for (MeshTouch& t : touches) {
      if (t.closest.kind != kind || same_point_kept(t)) continue;
      if (kind == FeatureKind::edge && face_has(edge_id_, edge_id_[3 * t.triangle + t.closest.index])) continue;
      if (kind == FeatureKind::vertex) {
        const std::uint32_t v = corner_vertex_[3 * t.triangle + t.closest.index];
        if (face_has(corner_vertex_, v) || kept_edge_has_vertex(v)) continue;
      }
      t.keep = true;
    }
}

}  // namespace soilcal::core
