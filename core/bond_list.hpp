#pragma once
/// Storage of the intact bonds (structure of arrays), keyed by stable particle ids so that
/// bonds survive neighbour rebuilds and particle re-sorting untouched: the bond pass looks the
/// slots up through the id -> slot map each step. Sorted by (a, b), which fixes the order of
/// the bond pass and so its summation order for any thread count.

#include <cstdint>
#include <vector>

#include "core/contact/bond.hpp"

namespace soilcal::core {

struct BondList {
  std::vector<std::uint32_t> a;    ///< smaller stable particle id
  std::vector<std::uint32_t> b;    ///< larger stable particle id
  std::vector<std::uint32_t> law;  ///< index into `laws` (one per form_bonds call)
  std::vector<BondState> state;    ///< in a's view (contact/bond.hpp)
  std::vector<BondLaw> laws;

  [[nodiscard]] std::size_t size() const { return a.size(); }
  [[nodiscard]] static std::uint64_t key(std::uint32_t lo, std::uint32_t hi) {
    return (static_cast<std::uint64_t>(lo) << 32) | hi;
  }
};

}  // namespace soilcal::core
