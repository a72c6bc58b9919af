// World bonds: formation between steps, the bond forces of each step, and the bond readouts.
#include "core/world.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "core/range_error.hpp"
#include "core/world_detail.hpp"

namespace soilcal::core {

using detail::fail;
using detail::kInf;

// Bonded pairs, after the contact loops and beside them (Liu et al. 2023, Eq. 11; EDEM lets the contact
// laws act on an overlapping bonded pair too). Serial in (a, b) order: bonds are few next to
// contacts, and their sums then do not depend on the thread count. Broken bonds are dropped.
void World::bond_forces() {
  if (bonds_.size() == 0) return;
  Vec3* const force = p_.force_N.data();
  Vec3* const torque = p_.torque_Nm.data();
  const Vec3* const pos = p_.position_m.data();
  const Vec3* const vel = p_.velocity_m_s.data();
  const Vec3* const omega = p_.omega_rad_s.data();
  const double* const rad = p_.radius_m.data();
  std::size_t kept = 0;
  for (std::size_t k = 0; k < bonds_.size(); ++k) {
    const std::uint32_t i = slot_[bonds_.a[k]], j = slot_[bonds_.b[k]];
    const Vec3 d = pos[j] - pos[i];
    const double r = norm(d);
    BondState& s = bonds_.state[k];
    if (r > 0.0) [[likely]] {
      BondInput in;
      in.normal = d * (1.0 / r);
      // the bond point halfway across the gap (or overlap), as the contact point of the pair loop
      const double half_overlap = 0.5 * (rad[i] + rad[j] - r);
      const double li = rad[i] - half_overlap, lj = rad[j] - half_overlap;
      in.velocity_m_s = vel[i] - vel[j] + cross(li * omega[i] + lj * omega[j], in.normal);
      in.omega_rel_rad_s = omega[i] - omega[j];
      in.spin_rad_s = 0.5 * dot(omega[i] + omega[j], in.normal);
      in.dt_s = dt_;
      const BondResult out = update_bond(bonds_.laws[bonds_.law[k]], in, s);
      if (out.broke != BondBreak::none) [[unlikely]] {
        ++(out.broke == BondBreak::normal ? broken_.normal : broken_.shear);
        continue;  // removed: from now on the pair meets only the contact laws
      }
      force[i] += out.force_N;
      force[j] -= out.force_N;
      // lever-arm torques of the shear force, as in the pair loop, plus the bond moment
      const Vec3 nxf = cross(in.normal, s.shear_N);
      torque[i] += li * nxf + out.moment_Nm;
      torque[j] += lj * nxf - out.moment_Nm;
    }
    if (kept != k) {
      bonds_.a[kept] = bonds_.a[k];
      bonds_.b[kept] = bonds_.b[k];
      bonds_.law[kept] = bonds_.law[k];
      bonds_.state[kept] = s;
    }
    ++kept;
  }
  bonds_.a.resize(kept);
  bonds_.b.resize(kept);
  bonds_.law.resize(kept);
  bonds_.state.resize(kept);
}

std::size_t World::form_bonds(const BondProperties& bond, const BondSelection& sel) {
  if (!initialized_) fail("form_bonds: call it after initialize() (bonds form between steps)");
  validate(bond);
  if (!(sel.contact_radius_factor > 0.0 && sel.contact_radius_factor <= 2.0))
    throw_out_of_range("bond selection.contact_radius_factor", sel.contact_radius_factor, {'(', 0, 2, ']'});
  const std::size_t nm = materials_.size();
  std::vector<char> selected(nm, sel.materials.empty() ? 1 : 0);
  for (const MaterialId m : sel.materials) {
    if (m >= nm) throw_out_of_range("bond selection.materials: material id", m, {'[', 0, double(nm), ')'});
    selected[m] = 1;
  }
  const BondLaw law = make_bond_law(bond);
  std::vector<std::uint64_t> existing(bonds_.size());
  for (std::size_t k = 0; k < bonds_.size(); ++k) existing[k] = BondList::key(bonds_.a[k], bonds_.b[k]);
  // bonds_ is sorted by (a, b), so `existing` is sorted
  const std::vector<std::uint64_t> fresh = bond_candidates(sel, selected, existing);
  check_bond_time_step(law, bond, fresh);
  if (fresh.empty()) return 0;
  merge_bonds(law, existing, fresh);
  return fresh.size();
}

// Sorted keys of the selected pairs within the contact radius, not of one clump, not bonded yet:
// candidates from a cell grid of their own (the Verlet list's reach is too short).
std::vector<std::uint64_t> World::bond_candidates(const BondSelection& sel, const std::vector<char>& selected,
                                                  const std::vector<std::uint64_t>& existing) const {
  const double factor = sel.contact_radius_factor;
  const std::size_t n = p_.size();
  double r_max = 0.0;
  for (std::size_t i = 0; i < n; ++i) r_max = std::max(r_max, p_.radius_m[i]);
  CellGrid grid;
  const std::vector<std::uint32_t> order = sort_into_cells(p_.position_m, 2.0 * factor * r_max, grid);
  std::vector<std::uint64_t> fresh;
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t i = order[k];
    if (!selected[p_.material[i]]) continue;
    for_each_later_in_stencil(grid, static_cast<std::uint32_t>(k), [&](std::uint32_t m) {
      const std::uint32_t j = order[m];
      if (!selected[p_.material[j]]) return;
      if (p_.body[i] != Particles::kNoBody && p_.body[i] == p_.body[j]) return;  // one clump
      if (!sel.include_fixed_pairs && p_.inv_mass[i] == 0.0 && p_.inv_mass[j] == 0.0) return;
      const double reach = factor * (p_.radius_m[i] + p_.radius_m[j]);
      if (!(norm_squared(p_.position_m[j] - p_.position_m[i]) < reach * reach)) return;
      const std::uint64_t key = BondList::key(std::min(p_.id[i], p_.id[j]), std::max(p_.id[i], p_.id[j]));
      if (std::binary_search(existing.begin(), existing.end(), key)) return;
      fresh.push_back(key);
    });
  }
  std::sort(fresh.begin(), fresh.end());
  return fresh;
}

// The bonds must not be what limits the step: 1/omega >= 5 dt for each bond mode of each pair.
void World::check_bond_time_step(const BondLaw& law, const BondProperties& bond,
                                 const std::vector<std::uint64_t>& fresh) const {
  constexpr double steps_per_radian = 5.0;
  for (const std::uint64_t key : fresh) {
    const auto ida = static_cast<std::uint32_t>(key >> 32), idb = static_cast<std::uint32_t>(key & 0xffffffffu);
    const std::uint32_t i = slot_[ida], j = slot_[idb];
    const Vec3 d = p_.position_m[j] - p_.position_m[i];
    const double r = norm(d);
    const Vec3 nrm = r > 0.0 ? d * (1.0 / r) : Vec3{0, 0, 1};
    const double half_overlap = 0.5 * (p_.radius_m[i] + p_.radius_m[j] - r);
    // rotational compliance of each side: 1/I and the lever arm of the bond point (for a clump
    // member, from the clump's centre of mass)
    auto side = [&](std::uint32_t s, double lever) {
      if (p_.inv_mass[s] == 0.0) return std::pair{0.0, 0.0};
      const Vec3 point = p_.position_m[s] + lever * nrm;
      const double arm =
          p_.body[s] == Particles::kNoBody ? std::abs(lever) : norm(point - clumps_[p_.body[s]].position_m);
      return std::pair{1.0 / p_.inertia_kg_m2[s], arm};
    };
    const auto [inv_ii, arm_i] = side(i, p_.radius_m[i] - half_overlap);
    const auto [inv_ij, arm_j] = side(j, -(p_.radius_m[j] - half_overlap));
    const double inv_m = p_.inv_mass[i] + p_.inv_mass[j];
    const double inv_rot = inv_ii + inv_ij;
    const double w2_normal = std::max(law.normal_N_m * inv_m, law.bend_Nm_rad * inv_rot);
    const double w2_shear =
        std::max(law.shear_N_m * (inv_m + arm_i * arm_i * inv_ii + arm_j * arm_j * inv_ij), law.twist_Nm_rad * inv_rot);
    const double w2 = std::max(w2_normal, w2_shear);
    if (w2 > 0.0 && 1.0 / std::sqrt(w2) < steps_per_radian * dt_) {
      const bool by_normal = w2_normal >= w2_shear;
      fail("bond." +
           std::string(by_normal ? "normal_stiffness_N_m3 = " + format_number(bond.normal_stiffness_N_m3)
                                 : "shear_stiffness_N_m3 = " + format_number(bond.shear_stiffness_N_m3)) +
           " is too stiff for the time step: spheres " + std::to_string(ida) + " and " + std::to_string(idb) +
           " get 1/omega = sqrt(m*/k) = " + format_number(1.0 / std::sqrt(w2)) + " s, below the allowed " +
           format_number(steps_per_radian) + " x time_step_s = " + format_number(steps_per_radian * dt_) +
           " s (lower the stiffness or the time step)");
    }
  }
}

// Adds the fresh bonds (unstressed, with `law`) to the list, keeping (a, b) order.
void World::merge_bonds(const BondLaw& law, const std::vector<std::uint64_t>& existing,
                        const std::vector<std::uint64_t>& fresh) {
  const auto law_index = static_cast<std::uint32_t>(bonds_.laws.size());
  bonds_.laws.push_back(law);
  std::vector<std::pair<std::uint64_t, std::size_t>> all;  // key, old index or npos for fresh
  constexpr std::size_t npos = static_cast<std::size_t>(-1);
  all.reserve(existing.size() + fresh.size());
  for (std::size_t k = 0; k < existing.size(); ++k) all.emplace_back(existing[k], k);
  for (const std::uint64_t key : fresh) all.emplace_back(key, npos);
  std::sort(all.begin(), all.end());
  BondList merged;
  merged.laws = std::move(bonds_.laws);
  for (const auto& [key, old] : all) {
    merged.a.push_back(static_cast<std::uint32_t>(key >> 32));
    merged.b.push_back(static_cast<std::uint32_t>(key & 0xffffffffu));
    merged.law.push_back(old == npos ? law_index : bonds_.law[old]);
    merged.state.push_back(old == npos ? BondState{} : bonds_.state[old]);
  }
  bonds_ = std::move(merged);
}

std::vector<BondInfo> World::bonds() const {
  std::vector<BondInfo> out;
  out.reserve(bonds_.size());
  for (std::size_t k = 0; k < bonds_.size(); ++k) {
    const std::uint32_t i = slot_[bonds_.a[k]], j = slot_[bonds_.b[k]];
    const Vec3 d = p_.position_m[j] - p_.position_m[i];
    const double r = norm(d);
    const Vec3 n = r > 0.0 ? d * (1.0 / r) : Vec3{};
    const BondState& s = bonds_.state[k];
    BondInfo b;
    b.a = bonds_.a[k];
    b.b = bonds_.b[k];
    b.force_N = s.normal_N * n + s.shear_N;
    b.moment_Nm = s.twist_Nm * n + s.bend_Nm;
    b.normal_force_N = s.normal_N;
    const BondStresses st = bond_stresses(bonds_.laws[bonds_.law[k]], s);
    b.normal_stress_Pa = st.normal_Pa;
    b.shear_stress_Pa = st.shear_Pa;
    out.push_back(b);
  }
  return out;
}

}  // namespace soilcal::core
