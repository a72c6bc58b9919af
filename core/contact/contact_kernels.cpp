#include "core/contact/contact_kernels.hpp"

#include <atomic>
#include <stdexcept>
#include <string>

namespace soilcal::core {

namespace portable {
ContactKernelTable contact_kernel_table();  // contact_kernels_isa.cpp
}
#ifdef SOILCAL_AVX512_KERNEL
namespace avx512 {
ContactKernelTable contact_kernel_table();  // contact_kernels_isa.cpp, -march=x86-64-v4
}
#endif

namespace {

bool cpu_has_avx512() {
#if defined(SOILCAL_AVX512_KERNEL) && (defined(__GNUC__) || defined(__clang__))
  // the x86-64-v4 set; GCC's and Clang's checks include the OS's saving of the AVX-512 state
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
         __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl");
#else
  return false;
#endif
}

struct Kernels {
  bool has_avx512 = cpu_has_avx512();
  ContactKernelTable portable_table = portable::contact_kernel_table();
#ifdef SOILCAL_AVX512_KERNEL
  ContactKernelTable avx512_table = avx512::contact_kernel_table();
#else
  ContactKernelTable avx512_table = portable_table;  // never used: has_avx512 is false
#endif
};

const Kernels& kernels() {
  static const Kernels k;
  return k;
}

// the table pair loops call through, once per batch: set on first use or by select_contact_kernel
std::atomic<const ContactKernelTable*> active_table{nullptr};

}  // namespace

bool contact_kernel_available(ContactKernel k) { return k == ContactKernel::portable || kernels().has_avx512; }

const ContactKernelTable& contact_kernel_table(ContactKernel k) {
  if (!contact_kernel_available(k))
    throw std::invalid_argument("contact kernel '" + std::string(contact_kernel_name(k)) +
                                "' is not available on this machine or build (portable is)");
  return k == ContactKernel::avx512 ? kernels().avx512_table : kernels().portable_table;
}

void select_contact_kernel(ContactKernel k) { active_table.store(&contact_kernel_table(k), std::memory_order_relaxed); }

const ContactKernelTable& active_contact_kernel_table() {
  const ContactKernelTable* t = active_table.load(std::memory_order_relaxed);
  if (t == nullptr) [[unlikely]] {
    t = &contact_kernel_table(kernels().has_avx512 ? ContactKernel::avx512 : ContactKernel::portable);
    active_table.store(t, std::memory_order_relaxed);
  }
  return *t;
}

ContactKernel active_contact_kernel() {
  return &active_contact_kernel_table() == &kernels().avx512_table ? ContactKernel::avx512 : ContactKernel::portable;
}

std::string_view contact_kernel_name(ContactKernel k) { return k == ContactKernel::avx512 ? "avx512" : "portable"; }

ContactKernel contact_kernel_from_name(std::string_view name) {
  if (name == "portable") return ContactKernel::portable;
  if (name == "avx512") return ContactKernel::avx512;
  throw std::invalid_argument("contact kernel '" + std::string(name) + "' is not one of: portable, avx512");
}

}  // namespace soilcal::core
