#pragma once
/// Verlet half list of particle pairs (CSR by the first slot) with the per-contact history, and
/// the carry-over of wall and mesh contact histories across rebuilds, keyed by stable ids. (Pair
/// histories carry over by a look into the previous list's row: World::previous_entry.)

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/contact/contact_types.hpp"

namespace soilcal::core {

/// Constants of a listed pair that only change with the radii and masses, i.e. never between
/// rebuilds: computed once per rebuild instead of once per contact and step (same expressions,
/// so the same bits).
struct PairConstants {
  double effective_radius_m = 0.0;     ///< R* = r_i r_j / (r_i + r_j) (Liu et al. 2023, Eq. 7)
  double effective_mass_kg = 0.0;      ///< m* = 1 / (1/m_i + 1/m_j), 0 for two fixed spheres
  double rolling_inertia_kg_m2 = 0.0;  ///< I_r of the EPSD damper: I_i' I_j' / (I_i' + I_j'), I' = I + m r^2
  double jkr_repulsion_factor = 0.0;   ///< 4 E* / (3 R*) of Liu et al. 2023, Eq. 1 (JKR only)
};

struct PairList {
  std::vector<std::uint32_t> first;      ///< row i spans entries [first[i], first[i+1])
  std::vector<std::uint32_t> other;      ///< slot j of each entry
  std::vector<std::uint32_t> row;        ///< slot i of each entry (the flat scan's, reach_scan.hpp)
  std::vector<ContactHistory> history;   ///< in the view of row slot i
  std::vector<std::uint8_t> active;      ///< 1 if history[e] is in use: rejected neighbours touch only this
  std::vector<PairConstants> constants;  ///< parallel to other
  /// (r_i + r_j + max_gap)^2 of each entry: the pair loop rejects a neighbour with its distance
  /// and this bound alone (radii, materials and the law are read only for pairs in reach)
  std::vector<double> reach2_m2;
};

/// Active wall or mesh contact histories saved across a rebuild under a stable key (the
/// particle's id, with the triangle for a mesh), always in the particle's view; sorted.
class SavedHistory {
 public:
  void clear() { items_.clear(); }
  /// Stores `h` under `key` without a change of view (wall contacts: always the particle's view).
  void save_key(std::uint64_t key, const ContactHistory& h) { items_.emplace_back(key, h); }
  [[nodiscard]] ContactHistory load_key(std::uint64_t key) const {
    auto it =
        std::lower_bound(items_.begin(), items_.end(), key, [](const auto& a, std::uint64_t k) { return a.first < k; });
    return it == items_.end() || it->first != key ? ContactHistory{} : it->second;
  }
  void finish() {
    std::sort(items_.begin(), items_.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  }
  [[nodiscard]] std::size_t size() const { return items_.size(); }

 private:
  std::vector<std::pair<std::uint64_t, ContactHistory>> items_;
};

}  // namespace soilcal::core
