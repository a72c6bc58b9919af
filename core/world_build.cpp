// World build API: materials and pairs, spheres, clumps, walls and their servo, before initialize().
#include "core/world.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "core/range_error.hpp"
#include "core/world_detail.hpp"

namespace soilcal::core {

using detail::fail;
using detail::kInf;

MaterialId World::add_material(const Material& material) {
  if (initialized_) fail("add_material: the world is already initialized");
  const std::size_t n = materials_.size();
  std::vector<std::optional<PairProperties>> grown((n + 1) * (n + 1));
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) grown[a * (n + 1) + b] = pair_props_[a * n + b];
  pair_props_.swap(grown);
  materials_.push_back(material);
  return static_cast<MaterialId>(n);
}

void World::set_pair_properties(MaterialId a, MaterialId b, const PairProperties& properties) {
  const std::size_t n = materials_.size();
  if (a >= n || b >= n) fail("set_pair_properties: material id out of range [0, " + std::to_string(n) + ")");
  pair_props_[a * n + b] = properties;
  pair_props_[b * n + a] = properties;
}

ParticleId World::add_sphere(const SphereSpec& s) {
  if (initialized_) fail("add_sphere: the world is already initialized");
  const auto id = static_cast<ParticleId>(p_.size());
  if (s.material >= materials_.size())
    throw_out_of_range("sphere " + std::to_string(id) + ".material", s.material,
                       {'[', 0, double(materials_.size()), ')'});
  if (!(s.radius_m > 0.0) || !std::isfinite(s.radius_m))
    throw_out_of_range("sphere " + std::to_string(id) + ".radius_m", s.radius_m, {'(', 0, kInf, ')'});
  const double rho = materials_[s.material].density_kg_m3;
  const double m = rho * 4.0 / 3.0 * std::numbers::pi * s.radius_m * s.radius_m * s.radius_m;
  const double inertia = 0.4 * m * s.radius_m * s.radius_m;  // solid sphere
  return push_sphere(s, m, inertia, !s.fixed, Particles::kNoBody);
}

ParticleId World::push_sphere(const SphereSpec& s, double m, double inertia, bool integrated, std::uint32_t body) {
  const auto id = static_cast<ParticleId>(p_.size());
  const bool member = body != Particles::kNoBody;
  p_.position_m.push_back(s.position_m);
  p_.velocity_m_s.push_back(s.velocity_m_s);
  p_.omega_rad_s.push_back(s.angular_velocity_rad_s);
  p_.force_N.push_back({});
  p_.torque_Nm.push_back({});
  p_.radius_m.push_back(s.radius_m);
  p_.mass_kg.push_back(m);
  p_.inv_mass.push_back(integrated || member ? 1.0 / m : 0.0);
  p_.inertia_kg_m2.push_back(inertia);
  p_.inv_inertia.push_back(integrated && !member ? 1.0 / inertia : 0.0);
  p_.gravity_mass_kg.push_back(integrated && !member ? m : 0.0);
  p_.rolling_magnitude_Nm.push_back(0.0);
  p_.material.push_back(s.material);
  p_.id.push_back(id);
  p_.body.push_back(body);
  slot_.push_back(id);
  return id;
}

TemplateId World::add_clump_template(const ClumpTemplate& shape) {
  if (initialized_) fail("add_clump_template: the world is already initialized");
  templates_.push_back({shape, union_mass_properties(shape.spheres)});
  return static_cast<TemplateId>(templates_.size() - 1);
}

ClumpId World::add_clump(const ClumpSpec& spec) {
  if (initialized_) fail("add_clump: the world is already initialized");
  const auto cid = static_cast<ClumpId>(clumps_.size());
  const std::string who = "clump " + std::to_string(cid);
  if (spec.shape >= templates_.size())
    throw_out_of_range(who + ".shape", spec.shape, {'[', 0, double(templates_.size()), ')'});
  if (spec.material >= materials_.size())
    throw_out_of_range(who + ".material", spec.material, {'[', 0, double(materials_.size()), ')'});
  if (!(spec.scale > 0.0) || !std::isfinite(spec.scale))
    throw_out_of_range(who + ".scale", spec.scale, {'(', 0, kInf, ')'});
  const TemplateData& t = templates_[spec.shape];
  const double rho = materials_[spec.material].density_kg_m3;
  const double sc = spec.scale, s5 = sc * sc * sc * sc * sc;
  Clump c;
  c.mass_kg = rho * t.mass.volume_m3 * sc * sc * sc;  // the union's volume, not the spheres' sum
  c.inertia_kg_m2 = {rho * t.mass.principal_m5[0] * s5, rho * t.mass.principal_m5[1] * s5,
                     rho * t.mass.principal_m5[2] * s5};
  c.orientation = normalized(normalized(spec.orientation) * t.mass.principal_axes);
  c.position_m = spec.position_m;
  c.velocity_m_s = spec.velocity_m_s;
  const Vec3 w_body = rotate_inverse(c.orientation, spec.angular_velocity_rad_s);
  c.angular_momentum = rotate(
      c.orientation, Vec3{c.inertia_kg_m2.x * w_body.x, c.inertia_kg_m2.y * w_body.y, c.inertia_kg_m2.z * w_body.z});
  for (const SphereElement& e : t.shape.spheres) {
    const Vec3 off = sc * rotate_inverse(t.mass.principal_axes, e.center_m - t.mass.center_m);
    const Vec3 arm = rotate(c.orientation, off);
    SphereSpec s;
    s.position_m = c.position_m + arm;
    s.radius_m = sc * e.radius_m;
    s.material = spec.material;
    s.velocity_m_s = c.velocity_m_s + cross(spec.angular_velocity_rad_s, arm);
    s.angular_velocity_rad_s = spec.angular_velocity_rad_s;
    c.offsets_m.push_back(off);
    c.members.push_back(push_sphere(s, c.mass_kg, c.inertia_kg_m2.x, true, cid));
  }
  clumps_.push_back(std::move(c));
  return cid;
}

WallId World::add_wall(std::string name, WallShape shape, MaterialId material, Vec3 velocity_m_s) {
  if (initialized_) fail("add_wall: the world is already initialized");
  if (material >= materials_.size())
    throw_out_of_range("wall '" + name + "'.material", material, {'[', 0, double(materials_.size()), ')'});
  Wall w;
  w.name = std::move(name);
  w.shape = shape;
  w.material = material;
  w.velocity_m_s = velocity_m_s;
  walls_.push_back(std::move(w));
  return static_cast<WallId>(walls_.size() - 1);
}

WallId World::add_open_box(const std::string& name, Vec3 lo, Vec3 hi, MaterialId material) {
  const Vec3 c = 0.5 * (lo + hi), h = 0.5 * (hi - lo);
  const WallId floor =
      add_wall(name + ".floor", RectangleWall{{c.x, c.y, lo.z}, {0, 0, 1}, {1, 0, 0}, h.x, h.y}, material);
  add_wall(name + ".-x", RectangleWall{{lo.x, c.y, c.z}, {1, 0, 0}, {0, 1, 0}, h.y, h.z}, material);
  add_wall(name + ".+x", RectangleWall{{hi.x, c.y, c.z}, {-1, 0, 0}, {0, 1, 0}, h.y, h.z}, material);
  add_wall(name + ".-y", RectangleWall{{c.x, lo.y, c.z}, {0, 1, 0}, {0, 0, 1}, h.z, h.x}, material);
  add_wall(name + ".+y", RectangleWall{{c.x, hi.y, c.z}, {0, -1, 0}, {0, 0, 1}, h.z, h.x}, material);
  return floor;
}

void World::set_wall_velocity(WallId wall, Vec3 velocity_m_s) { walls_.at(wall).velocity_m_s = velocity_m_s; }

void World::set_wall_servo(WallId wall, std::optional<ServoControl> servo) {
  walls_.at(wall).servo = servo;
  if (initialized_) validate_servo(walls_[wall]);
}

void World::validate_servo(const Wall& w) const {
  if (!w.servo) return;
  const std::string who = "wall '" + w.name + "'.servo";
  if (std::holds_alternative<CylinderWall>(w.shape))
    fail(who + ": only plane and rectangle walls can be servo-controlled");
  if (!(w.servo->target_force_N >= 0.0) || !std::isfinite(w.servo->target_force_N))
    throw_out_of_range(who + ".target_force_N", w.servo->target_force_N, {'[', 0, kInf, ')'});
  if (!(w.servo->gain_m_s_per_N > 0.0) || !std::isfinite(w.servo->gain_m_s_per_N))
    throw_out_of_range(who + ".gain_m_s_per_N", w.servo->gain_m_s_per_N, {'(', 0, kInf, ')'});
  if (!(w.servo->max_speed_m_s > 0.0) || !std::isfinite(w.servo->max_speed_m_s))
    throw_out_of_range(who + ".max_speed_m_s", w.servo->max_speed_m_s, {'(', 0, kInf, ')'});
}

}  // namespace soilcal::core
