#pragma once
/// Structure-of-arrays storage of the spheres. Slots are re-sorted by cell at neighbour
/// rebuilds for cache locality; `id` is the stable particle id that survives re-sorting.

#include <cstdint>
#include <vector>

#include "core/vec3.hpp"

namespace soilcal::core {

struct Particles {
  std::vector<Vec3> position_m;
  std::vector<Vec3> velocity_m_s;  ///< mid-step velocity once stepping (see World::step)
  std::vector<Vec3> omega_rad_s;
  std::vector<Vec3> force_N;  ///< total force of the last evaluation (contacts + gravity)
  std::vector<Vec3> torque_Nm;
  std::vector<double> radius_m;
  std::vector<double> mass_kg;
  std::vector<double> inv_mass;              ///< 0 for fixed particles; 1/clump mass for clump members (m*)
  std::vector<double> inertia_kg_m2;         ///< clump members: the clump's smallest principal moment
  std::vector<double> inv_inertia;           ///< 0 for fixed particles
  std::vector<double> gravity_mass_kg;       ///< mass_kg, or 0 for fixed particles
  std::vector<double> rolling_magnitude_Nm;  ///< constant-torque rolling sum of this step
  std::vector<std::uint32_t> material;
  std::vector<std::uint32_t> id;
  std::vector<std::uint32_t> body;  ///< clump index, or kNoBody for a free sphere

  static constexpr std::uint32_t kNoBody = 0xffffffffu;

  [[nodiscard]] std::size_t size() const { return id.size(); }

  /// Reorders every array so that new slot k holds old slot order[k] (at rebuilds only).
  void permute(const std::vector<std::uint32_t>& order) {
    permute_one(position_m, order, scratch_vec3_);
    permute_one(velocity_m_s, order, scratch_vec3_);
    permute_one(omega_rad_s, order, scratch_vec3_);
    permute_one(force_N, order, scratch_vec3_);
    permute_one(torque_Nm, order, scratch_vec3_);
    permute_one(radius_m, order, scratch_double_);
    permute_one(mass_kg, order, scratch_double_);
    permute_one(inv_mass, order, scratch_double_);
    permute_one(inertia_kg_m2, order, scratch_double_);
    permute_one(inv_inertia, order, scratch_double_);
    permute_one(gravity_mass_kg, order, scratch_double_);
    permute_one(rolling_magnitude_Nm, order, scratch_double_);
    permute_one(material, order, scratch_index_);
    permute_one(id, order, scratch_index_);
    permute_one(body, order, scratch_index_);
  }

 private:
  // Each array is reordered into a scratch one of its type, and the two swapped: the scratch then
  // holds the old array, of the same size, for the next array of that type, so a rebuild neither
  // allocates nor zeroes 15 arrays (0.95 -> 0.78 % of the paper AoR's samples, docs/PERFORMANCE.md).
  template <class T>
  static void permute_one(std::vector<T>& v, const std::vector<std::uint32_t>& order, std::vector<T>& scratch) {
    scratch.resize(v.size());
    for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = v[order[k]];
    v.swap(scratch);
  }
  std::vector<Vec3> scratch_vec3_;
  std::vector<double> scratch_double_;
  std::vector<std::uint32_t> scratch_index_;
};

}  // namespace soilcal::core
