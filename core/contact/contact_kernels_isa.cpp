// The contact kernel table of one instruction set: compiled once per kernel by
// core/CMakeLists.txt, with SOILCAL_KERNEL_NS naming the kernel (portable, avx512), its -march,
// and -ffp-contract=off (contact_kernels.hpp says why). The functions live in that namespace,
// so the copies never merge at link time.
#include "core/contact/contact_kernels.hpp"

#ifndef SOILCAL_KERNEL_NS
#error "SOILCAL_KERNEL_NS must name the kernel (core/CMakeLists.txt)"
#endif

namespace soilcal::core::SOILCAL_KERNEL_NS {

namespace {
template <NormalModel N, RollingModel R>
void resolve(const PairLaw& law, double dt_s, ContactBatch& b) {
  resolve_batch<N, R>(law, dt_s, b);
}
}  // namespace

ContactKernelTable contact_kernel_table() {
  ContactKernelTable t;
  t.resolve[0][0] = &resolve<NormalModel::hertz, RollingModel::none>;
  t.resolve[0][1] = &resolve<NormalModel::hertz, RollingModel::constant_torque>;
  t.resolve[0][2] = &resolve<NormalModel::hertz, RollingModel::epsd>;
  t.resolve[1][0] = &resolve<NormalModel::jkr, RollingModel::none>;
  t.resolve[1][1] = &resolve<NormalModel::jkr, RollingModel::constant_torque>;
  t.resolve[1][2] = &resolve<NormalModel::jkr, RollingModel::epsd>;
  return t;
}

}  // namespace soilcal::core::SOILCAL_KERNEL_NS
