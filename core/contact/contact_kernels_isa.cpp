// The contact kernel table of one instruction set: compiled once per kernel by
// core/CMakeLists.txt, with SOILCAL_KERNEL_NS naming the kernel (portable, avx512), its -march,
// and -ffp-contract=off (contact_kernels.hpp says why). The functions live in that namespace,
// so the copies never merge at link time.
#include "core/contact/contact_kernels.hpp"

#if defined(__AVX512F__) && defined(__AVX512VL__) && defined(__AVX512BW__)
#include <immintrin.h>
#define SOILCAL_SCAN_AVX512 1
#endif

#ifndef SOILCAL_KERNEL_NS
#error "SOILCAL_KERNEL_NS must name the kernel (core/CMakeLists.txt)"
#endif

namespace soilcal::core::SOILCAL_KERNEL_NS {

namespace {
template <NormalModel N, RollingModel R>
void resolve(const PairLaw& law, double dt_s, ContactBatch& b) {
  resolve_batch<N, R>(law, dt_s, b);
}

#ifdef SOILCAL_SCAN_AVX512
// scan_scalar 8 entries at a time: the positions gathered (a Vec3 is 3 doubles, so slot s's x is
// at 3 s), the same fma(z, z, fma(x, x, y y)) lane by lane, the entries in reach compressed in
// registers and stored whole (the buffer's slack takes the lanes past them; a compress straight
// to memory is microcoded on Zen 4).
std::uint32_t scan(const ReachScanInput& in, std::uint32_t begin, std::uint32_t end, InReach& out) {
  out.size = out.broken_size = 0;
  const double* const x = &in.position_m[0].x;
  const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7), three = _mm256_set1_epi32(3);
  const __m512d zero = _mm512_setzero_pd();
  std::uint32_t e = begin;
  while (e < end && !out.full()) {
    const std::uint32_t at = e, count = end - e >= 8 ? 8 : end - e;
    e += count;
    const auto m = static_cast<__mmask8>((1u << count) - 1u);
    const __m256i row = _mm256_maskz_loadu_epi32(m, in.row + at), other = _mm256_maskz_loadu_epi32(m, in.other + at);
    const __m256i at_j = _mm256_mullo_epi32(other, three);
    __m512d xi[3];
    const std::uint32_t first_row = in.row[at], last_row = in.row[at + count - 1];
    if (last_row - first_row < 8 && first_row + 8 <= in.particles) [[likely]] {
      // the rows of 8 entries mostly lie within 8 slots: their 24 coordinates loaded whole and
      // picked by lane (two permutes and a blend per coordinate) instead of gathered; 6 % of the
      // paper AoR (110.4 against 116.9 s with the gather, docs/PERFORMANCE.md)
      const double* const p = x + 3 * static_cast<std::size_t>(first_row);
      const __m512d a = _mm512_loadu_pd(p), b = _mm512_loadu_pd(p + 8), c = _mm512_loadu_pd(p + 16);
      const __m512i rel = _mm512_cvtepu32_epi64(
          _mm256_mullo_epi32(_mm256_sub_epi32(row, _mm256_set1_epi32(static_cast<int>(first_row))), three));
      for (int k = 0; k < 3; ++k) {
        const __m512i at = _mm512_add_epi64(rel, _mm512_set1_epi64(k));
        const __mmask8 high = _mm512_cmpge_epu64_mask(at, _mm512_set1_epi64(16));
        xi[k] = _mm512_mask_blend_pd(high, _mm512_permutex2var_pd(a, at, b), _mm512_permutexvar_pd(at, c));
      }
    } else {
      const __m256i at_i = _mm256_mullo_epi32(row, three);
      for (int k = 0; k < 3; ++k) xi[k] = _mm512_mask_i32gather_pd(zero, m, at_i, x + k, 8);
    }
    const auto component = [&](int k) {
      return _mm512_sub_pd(_mm512_mask_i32gather_pd(zero, m, at_j, x + k, 8), xi[k]);
    };
    const __m512d dx = component(0), dy = component(1), dz = component(2);
    const __m512d d2 = _mm512_fmadd_pd(dz, dz, _mm512_fmadd_pd(dx, dx, _mm512_mul_pd(dy, dy)));
    const __mmask8 reach = _mm512_mask_cmp_pd_mask(m, d2, _mm512_maskz_loadu_pd(m, in.reach2_m2 + at), _CMP_LT_OQ);
    const __m128i used = _mm_maskz_loadu_epi8(m, in.active + at);
    const auto broken = static_cast<__mmask8>(m & ~reach & _mm_test_epi8_mask(used, used));
    if ((reach | broken) == 0) continue;  // a sparse list (a lattice's lateral neighbours): nothing to store
    const __m256i entry = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(at)), lanes);
    const std::size_t k = out.size;
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out.entry + k), _mm256_maskz_compress_epi32(reach, entry));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out.row + k), _mm256_maskz_compress_epi32(reach, row));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out.other + k), _mm256_maskz_compress_epi32(reach, other));
    _mm512_storeu_pd(out.dx_m + k, _mm512_maskz_compress_pd(reach, dx));
    _mm512_storeu_pd(out.dy_m + k, _mm512_maskz_compress_pd(reach, dy));
    _mm512_storeu_pd(out.dz_m + k, _mm512_maskz_compress_pd(reach, dz));
    _mm512_storeu_pd(out.distance_m + k, _mm512_maskz_compress_pd(reach, _mm512_sqrt_pd(d2)));
    out.size += static_cast<std::size_t>(__builtin_popcount(reach));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out.broken + out.broken_size),
                        _mm256_maskz_compress_epi32(broken, entry));
    out.broken_size += static_cast<std::size_t>(__builtin_popcount(broken));
  }
  return e;
}
#else
std::uint32_t scan(const ReachScanInput& in, std::uint32_t begin, std::uint32_t end, InReach& out) {
  return scan_scalar(in, begin, end, out);
}
#endif
}  // namespace

ContactKernelTable contact_kernel_table() {
  ContactKernelTable t;
  t.resolve[0][0] = &resolve<NormalModel::hertz, RollingModel::none>;
  t.resolve[0][1] = &resolve<NormalModel::hertz, RollingModel::constant_torque>;
  t.resolve[0][2] = &resolve<NormalModel::hertz, RollingModel::epsd>;
  t.resolve[1][0] = &resolve<NormalModel::jkr, RollingModel::none>;
  t.resolve[1][1] = &resolve<NormalModel::jkr, RollingModel::constant_torque>;
  t.resolve[1][2] = &resolve<NormalModel::jkr, RollingModel::epsd>;
  t.scan_reach = &scan;
  return t;
}

}  // namespace soilcal::core::SOILCAL_KERNEL_NS
