#pragma once
/// The batched contact pipeline (resolve_batch, contact_batch.hpp) compiled once per instruction
/// set and chosen at run time: the build's own target (`portable`, -march=SOILCAL_ARCH) and, on
/// x86-64, an AVX-512 copy (x86-64-v4) taken when the CPU and the OS support it. The AVX-512
/// copy runs the vectorised loop 8 pairs wide instead of 4: about half the time of the kernel
/// on a Zen 5 (docs/PERFORMANCE.md).
///
/// Both copies give the same bits. The kernel is compiled without FMA contraction
/// (-ffp-contract=off, core/CMakeLists.txt), so each copy evaluates the same IEEE operations in
/// source order (+, -, *, /, sqrt are correctly rounded; no libm call but cbrt, which is scalar in
/// both), lane by lane: the vector width changes how many pairs go at once, never a result.
/// tests/core/contact_kernels_test.cpp checks it bit for bit on every model combination.

#include <string_view>

#include "core/contact/contact_batch.hpp"
#include "core/neighbors/reach_scan.hpp"

namespace soilcal::core {

enum class ContactKernel { portable, avx512 };

using ContactKernelFunction = void (*)(const PairLaw& law, double dt_s, ContactBatch& b);
using ReachScanFunction = std::uint32_t (*)(const ReachScanInput& in, std::uint32_t begin, std::uint32_t end,
                                            InReach& out);

/// The kernel of each model combination, [normal][rolling], and the pair loop's reach scan
/// (reach_scan.hpp), one of each per instruction set.
struct ContactKernelTable {
  ContactKernelFunction resolve[2][3] = {};
  ReachScanFunction scan_reach = nullptr;
};

/// Whether this build has the kernel and this machine can run it.
bool contact_kernel_available(ContactKernel k);
/// The kernel the engine uses: avx512 where available, else portable, unless selected.
ContactKernel active_contact_kernel();
/// Uses `k` from now on in every world of the process (benchmarks and tests; set it before
/// worlds step). Throws std::invalid_argument when it is not available here.
void select_contact_kernel(ContactKernel k);
std::string_view contact_kernel_name(ContactKernel k);
/// "portable" or "avx512"; throws std::invalid_argument naming the allowed values otherwise.
ContactKernel contact_kernel_from_name(std::string_view name);

const ContactKernelTable& contact_kernel_table(ContactKernel k);
const ContactKernelTable& active_contact_kernel_table();

/// The reach scan of the active kernel: the same entries on every instruction set.
inline std::uint32_t scan_reach(const ReachScanInput& in, std::uint32_t begin, std::uint32_t end, InReach& out) {
  return active_contact_kernel_table().scan_reach(in, begin, end, out);
}

/// resolve_batch<N, R> in the active kernel.
template <NormalModel N, RollingModel R>
void resolve_contacts(const PairLaw& law, double dt_s, ContactBatch& b) {
  active_contact_kernel_table().resolve[static_cast<int>(N)][static_cast<int>(R)](law, dt_s, b);
}

}  // namespace soilcal::core
