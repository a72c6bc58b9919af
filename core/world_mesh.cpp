// World mesh walls: the build API, the prescribed motion, the candidates of each neighbour
// rebuild and the contact loop. Mesh contacts use the wall laws (pair law of the particle's and
// the mesh's materials, R* = r_i) through the same resolve_contact as the analytic walls.
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "core/range_error.hpp"
#include "core/world.hpp"
#include "core/world_detail.hpp"

namespace soilcal::core {

using detail::fail;
using detail::kInf;

namespace {

std::uint64_t mesh_key(std::uint32_t particle_id, std::uint32_t triangle) {
  return (static_cast<std::uint64_t>(particle_id) << 32) | triangle;
}

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// A fresh contact carries on the spring of one that just ended on this particle when their
// normals agree within ~8 degrees: a sphere rolling from a triangle onto its neighbour across a
// flat or gently bent edge keeps its tangential history (LIGGGHTS does the same between
// coplanar neighbours, fix contacthistory/mesh).
constexpr double kHandoverCos = 0.99;

}  // namespace

MeshId World::add_mesh(std::string name, const std::vector<Triangle>& triangles, MaterialId material, MeshMotion motion,
                       std::optional<Vec3> reference_point_m) {
  if (initialized_) fail("add_mesh: the world is already initialized");
  const std::string who = "mesh '" + name + "'";
  if (material >= materials_.size())
    throw_out_of_range(who + ".material", material, {'[', 0, double(materials_.size()), ')'});
  if (triangles.empty()) fail(who + ": no triangles");
  validate_triangles(triangles, who);
  if (!finite(motion.velocity_m_s) || !finite(motion.angular_velocity_rad_s))
    fail(who + ": motion velocities must be finite");
  const TriangleMesh world_frame(triangles);
  const Vec3 ref = reference_point_m.value_or(0.5 * (world_frame.bounds().lo_m + world_frame.bounds().hi_m));
  if (!finite(ref)) fail(who + ": reference_point_m must be finite");
  std::vector<Triangle> body = triangles;
  for (Triangle& t : body) t = {t.a - ref, t.b - ref, t.c - ref};
  MeshWall m;
  m.name = std::move(name);
  m.mesh = TriangleMesh(std::move(body));
  m.material = material;
  m.position_m = ref;
  m.motion = motion;
  meshes_.push_back(std::move(m));
  return static_cast<MeshId>(meshes_.size() - 1);
}

void World::set_mesh_motion(MeshId mesh, MeshMotion motion) {
  MeshWall& m = meshes_.at(mesh);
  if (!finite(motion.velocity_m_s) || !finite(motion.angular_velocity_rad_s))
    fail("mesh '" + m.name + "': motion velocities must be finite");
  m.motion = motion;
}

std::vector<Triangle> World::mesh_triangles_m(MeshId mesh) const {
  const MeshWall& m = meshes_.at(mesh);
  std::vector<Triangle> out = m.mesh.triangles();
  auto place = [&](const Vec3& x) { return m.position_m + rotate(m.orientation, x); };
  for (Triangle& t : out) t = {place(t.a), place(t.b), place(t.c)};
  return out;
}

// Prescribed motion: translate, then turn about the reference point; the fastest point's
// travel feeds the mesh's own skin check (refresh_moved_meshes), not the world's rebuild.
void World::move_meshes(double dt) {
  for (MeshWall& m : meshes_) {
    m.position_m += dt * m.motion.velocity_m_s;
    const double w = norm(m.motion.angular_velocity_rad_s);
    if (w > 0.0)
      m.orientation = normalized(axis_angle(m.motion.angular_velocity_rad_s * (1.0 / w), w * dt) * m.orientation);
    m.travel_m += (norm(m.motion.velocity_m_s) + w * m.mesh.bounding_radius_m()) * dt;
  }
}

SavedHistory World::save_mesh_history(const MeshWall& m) const {
  SavedHistory saved;
  for (std::size_t g = 0; g < m.particle.size(); ++g)
    for (std::uint32_t e = m.first[g]; e < m.first[g + 1]; ++e)
      if (m.history[e].active || m.history[e].touched)
        saved.save_key(mesh_key(p_.id[m.particle[g]], m.triangle[e]), m.history[e]);
  saved.finish();
  return saved;
}

std::vector<SavedHistory> World::save_mesh_histories() const {
  std::vector<SavedHistory> saved;
  for (const MeshWall& m : meshes_) saved.push_back(save_mesh_history(m));
  return saved;
}

// At a neighbour rebuild (particles just sorted into the cell grid): every mesh's candidates.
// The bins are in the mesh frame, so they are built once (cells of about one reach diameter)
// and never rebuilt as the mesh moves.
void World::find_mesh_candidates(const std::vector<SavedHistory>& saved, double r_max) {
  const std::size_t nm = materials_.size();
  for (std::size_t w = 0; w < meshes_.size(); ++w) {
    MeshWall& m = meshes_[w];
    m.grow_m = 0.0;
    for (std::size_t a = 0; a < nm; ++a) m.grow_m = std::max(m.grow_m, reach_[a * nm + m.material]);
    m.grow_m += r_max;
    if (!m.mesh.binned()) m.mesh.bin(2.0 * m.grow_m);
    find_candidates_of(m, saved[w], 0.0);
  }
}

// Between rebuilds a mesh that has moved (with the particles) a skin since its candidates were
// found gets new ones, so a fast tool does not force the whole pair list to be rebuilt.
void World::refresh_moved_meshes() {
  for (MeshWall& m : meshes_)
    if (m.travel_m + (travel_since_build_m_ - m.particle_travel_at_build_m) > skin_)
      find_candidates_of(m, save_mesh_history(m), travel_since_build_m_);
}

// The particles in the cells around the mesh's posed box, and for each the triangles of the
// bins around it whose closest point is within the particle's reach (radius, max gap and skin),
// in triangle order; histories come back from `saved`. `particle_travel_m` bounds how far the
// particles have moved since they were sorted into the cells: the cell search grows by it.
void World::find_candidates_of(MeshWall& m, const SavedHistory& saved, double particle_travel_m) {
  const std::size_t nm = materials_.size();
  m.particle.clear();
  m.first.clear();
  m.triangle.clear();
  m.history.clear();
  Vec3 lo{kInf, kInf, kInf}, hi{-kInf, -kInf, -kInf};
  const WallBounds& b = m.mesh.bounds();
  for (int k = 0; k < 8; ++k) {  // the posed corners of the body-frame box
    const Vec3 c{k & 1 ? b.hi_m.x : b.lo_m.x, k & 2 ? b.hi_m.y : b.lo_m.y, k & 4 ? b.hi_m.z : b.lo_m.z};
    const Vec3 x = m.position_m + rotate(m.orientation, c);
    lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
    hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
  }
  const double g = m.grow_m + particle_travel_m;
  const CellRange cells = cells_overlapping(grid_, lo - Vec3{g, g, g}, hi + Vec3{g, g, g});
  std::vector<std::uint32_t>& near = mesh_near_;
  for (int z = cells.lo[2]; z <= cells.hi[2]; ++z)
    for (int y = cells.lo[1]; y <= cells.hi[1]; ++y)
      for (int x = cells.lo[0]; x <= cells.hi[0]; ++x) {
        const int cell = grid_.cell_index(x, y, z);
        for (std::uint32_t i = grid_.cell_start[cell]; i < grid_.cell_start[cell + 1]; ++i) {
          const Vec3 xb = rotate_inverse(m.orientation, p_.position_m[i] - m.position_m);
          const double reach = p_.radius_m[i] + reach_[p_.material[i] * nm + m.material];
          near.clear();
          m.mesh.near(xb, reach, near);
          const auto start = static_cast<std::uint32_t>(m.triangle.size());
          for (const std::uint32_t k : near) {
            if (norm_squared(m.mesh.closest(k, xb).point - xb) >= reach * reach) continue;
            m.triangle.push_back(k);
            m.history.push_back(saved.load_key(mesh_key(p_.id[i], k)));
          }
          if (m.triangle.size() == start) continue;
          m.particle.push_back(i);
          m.first.push_back(start);
        }
      }
  m.first.push_back(static_cast<std::uint32_t>(m.triangle.size()));
  m.travel_m = 0.0;
  m.particle_travel_at_build_m = particle_travel_m;
}

// Hands the spring of a contact that ended this step to a kept contact that starts now (see
// kHandoverCos). `touches` are particle g's kept and dropped touches in reach.
void World::hand_over_histories(MeshWall& m, std::size_t g, const Vec3& xb, const std::vector<MeshTouch>& touches) {
  auto kept = [&](std::uint32_t e) {
    for (const MeshTouch& t : touches)
      if (t.tag == e) return t.keep;
    return false;
  };
  for (const MeshTouch& t : touches) {
    if (!t.keep || m.history[t.tag].active || m.history[t.tag].touched || !(t.distance_m > 0.0)) continue;
    const Vec3 n = (t.closest.point - xb) * (1.0 / t.distance_m);
    std::uint32_t donor = 0;
    double best = kHandoverCos;
    for (std::uint32_t e = m.first[g]; e < m.first[g + 1]; ++e) {
      if (!m.history[e].active || kept(e)) continue;
      const Vec3 d = m.mesh.closest(m.triangle[e], xb).point - xb;
      const double l = norm(d);
      if (l > 0.0 && dot(d, n) > best * l) {
        best = dot(d, n) / l;
        donor = e + 1;
      }
    }
    if (donor == 0) continue;
    m.history[t.tag] = m.history[donor - 1];
    m.history[donor - 1] = ContactHistory{};
  }
}

template <NormalModel N, RollingModel R>
void World::mesh_forces() {
  const std::size_t nm = materials_.size();
  std::vector<MeshTouch>& touches = mesh_touches_;
  refresh_moved_meshes();
  for (MeshWall& m : meshes_) {
    m.force_N = {};
    m.torque_Nm = {};
    m.contacts = 0;
    for (std::size_t g = 0; g < m.particle.size(); ++g) {
      const std::uint32_t i = m.particle[g];
      const double ri = p_.radius_m[i];
      const PairLaw& law = laws_[p_.material[i] * nm + m.material];
      const Vec3 xb = rotate_inverse(m.orientation, p_.position_m[i] - m.position_m);
      const double touch2 = (ri + law.max_gap_m) * (ri + law.max_gap_m);
      touches.clear();
      for (std::uint32_t e = m.first[g]; e < m.first[g + 1]; ++e) {
        const TrianglePoint tp = m.mesh.closest(m.triangle[e], xb);
        const double d2 = norm_squared(tp.point - xb);
        if (d2 < touch2) touches.push_back({m.triangle[e], tp, std::sqrt(d2), e, false});
      }
      if (!touches.empty()) {
        m.mesh.select_contacts(touches);
        hand_over_histories(m, g, xb, touches);
      }
      for (MeshTouch& t : touches) {
        ContactHistory& h = m.history[t.tag];
        if (!t.keep || !(t.distance_m > 0.0)) {
          t.keep = false;
          continue;
        }
        const Vec3 n = rotate(m.orientation, (t.closest.point - xb) * (1.0 / t.distance_m));  // centre to wall
        const double li = t.distance_m;
        const Vec3 contact_point = p_.position_m[i] + li * n;
        const Vec3 wall_v =
            m.motion.velocity_m_s + cross(m.motion.angular_velocity_rad_s, contact_point - m.position_m);
        ContactInput in;
        in.normal = n;
        in.overlap_m = ri - li;
        in.effective_radius_m = ri;  // Liu et al. 2023, Eq. 7 with R_wall = infinity, as the walls
        in.effective_mass_kg = p_.inv_mass[i] > 0.0 ? p_.mass_kg[i] : 0.0;
        in.velocity_m_s = p_.velocity_m_s[i] - wall_v + cross(li * p_.omega_rad_s[i], n);
        if constexpr (R == RollingModel::epsd) {
          in.omega_rel_rad_s = p_.omega_rad_s[i] - m.motion.angular_velocity_rad_s;
          in.rolling_inertia_kg_m2 = p_.inertia_kg_m2[i] + p_.mass_kg[i] * ri * ri;
        }
        in.radius_i_m = ri;
        in.radius_j_m = 0.0;
        in.dt_s = dt_;
        const ContactOutput out = resolve_contact<N, R>(law, in, h);
        t.keep = out.in_contact;  // from here: in contact this step
        if (!out.in_contact) continue;
        ++m.contacts;
        if (in.overlap_m > settings_.max_overlap_fraction * ri) [[unlikely]]
          record(SimulationError::Kind::overlap, i, in.overlap_m);
        p_.force_N[i] += out.force_N;
        p_.torque_Nm[i] += li * cross(n, out.tangential_N);
        if constexpr (R == RollingModel::constant_torque) {
          p_.rolling_magnitude_Nm[i] += out.rolling_magnitude_i_Nm;
        } else if constexpr (R == RollingModel::epsd) {
          p_.torque_Nm[i] += out.rolling_torque_Nm;
        }
        m.force_N -= out.force_N;
        m.torque_Nm -= cross(contact_point - m.position_m, out.force_N);
      }
      // the entries not in contact now lose their spring (unless handed over above)
      for (std::uint32_t e = m.first[g]; e < m.first[g + 1]; ++e) {
        ContactHistory& h = m.history[e];
        if (!(h.active || h.touched)) continue;
        bool in_contact = false;
        for (const MeshTouch& t : touches) in_contact = in_contact || (t.tag == e && t.keep);
        if (!in_contact) h = ContactHistory{};
      }
    }
    wall_contacts_ += m.contacts;
  }
}

#define SOILCAL_MESH_FORCES(N, R) template void World::mesh_forces<NormalModel::N, RollingModel::R>();
SOILCAL_MESH_FORCES(hertz, none)
SOILCAL_MESH_FORCES(hertz, constant_torque)
SOILCAL_MESH_FORCES(hertz, epsd)
SOILCAL_MESH_FORCES(jkr, none)
SOILCAL_MESH_FORCES(jkr, constant_torque)
SOILCAL_MESH_FORCES(jkr, epsd)
#undef SOILCAL_MESH_FORCES

}  // namespace soilcal::core
