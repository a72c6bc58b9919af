#pragma once
/// The pair loop's first pass: which listed pairs are in reach this step. It scans the list's
/// entries flat (not row by row) and writes the ones with |d|^2 < reach^2 into a compacted
/// buffer, with d and |d|, so that the gather (World::pair_rows) meets no data-dependent branch
/// per neighbour: on the paper AoR a third of the listed neighbours are out of reach, and the
/// mispredicted reach test and row ends were a fifth of the pair loop (docs/PERFORMANCE.md).
///
/// |d|^2 is fma(z, z, fma(x, x, y y)) in both copies (scan_scalar, and the AVX-512 one 8 entries
/// at a time, contact_kernels_isa.cpp), the expression the pair loop evaluated before, so the
/// list of pairs in reach and every bit downstream are what they were; |d| is its correctly
/// rounded square root, taken here for 8 entries at once instead of one by one in the gather.

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "core/vec3.hpp"

namespace soilcal::core {

/// |d|^2 as the pair loop compares it with a pair's reach^2 (both loops, World::pair_rows).
[[gnu::always_inline]] inline double reach_distance2(const Vec3& d) {
  return std::fma(d.z, d.z, std::fma(d.x, d.x, d.y * d.y));
}

/// What the scan reads: the list (one row and one other slot per entry) and the positions.
struct ReachScanInput {
  const Vec3* position_m = nullptr;
  std::size_t particles = 0;  ///< the slots of position_m
  const std::uint32_t* row = nullptr;
  const std::uint32_t* other = nullptr;
  const double* reach2_m2 = nullptr;
  const std::uint8_t* active = nullptr;
};

/// The entries found in reach, in list order, and those out of reach whose history is in use
/// (the contacts that broke: their histories are reset).
struct InReach {
  static constexpr std::size_t kCapacity = 128;  ///< a scan stops when fewer than kSlack slots are left
  static constexpr std::size_t kSlack = 8;       ///< one vector of entries
  std::size_t size = 0, broken_size = 0;
  alignas(64) std::uint32_t entry[kCapacity + kSlack];
  alignas(64) std::uint32_t row[kCapacity + kSlack];
  alignas(64) std::uint32_t other[kCapacity + kSlack];
  alignas(64) double dx_m[kCapacity + kSlack];
  alignas(64) double dy_m[kCapacity + kSlack];
  alignas(64) double dz_m[kCapacity + kSlack];
  alignas(64) double distance_m[kCapacity + kSlack];
  alignas(64) std::uint32_t broken[kCapacity + kSlack];

  [[nodiscard]] bool full() const { return size > kCapacity - kSlack || broken_size > kCapacity - kSlack; }
};

/// Scans entries [begin, end) into `out` (emptied first) until it is full; returns the first
/// entry not scanned. Writes every entry to the next free slot and advances by the test, so the
/// loop has no branch on it.
[[gnu::always_inline]] inline std::uint32_t scan_scalar(const ReachScanInput& in, std::uint32_t begin,
                                                        std::uint32_t end, InReach& out) {
  out.size = out.broken_size = 0;
  std::uint32_t e = begin;
  for (; e < end && !out.full(); ++e) {
    const Vec3 d = in.position_m[in.other[e]] - in.position_m[in.row[e]];
    const double d2 = reach_distance2(d);
    const bool reach = d2 < in.reach2_m2[e];
    const std::size_t k = out.size;
    out.entry[k] = e;
    out.row[k] = in.row[e];
    out.other[k] = in.other[e];
    out.dx_m[k] = d.x;
    out.dy_m[k] = d.y;
    out.dz_m[k] = d.z;
    out.distance_m[k] = std::sqrt(d2);
    out.size += reach ? 1 : 0;
    out.broken[out.broken_size] = e;
    out.broken_size += !reach && in.active[e] != 0 ? 1 : 0;
  }
  return e;
}

}  // namespace soilcal::core
