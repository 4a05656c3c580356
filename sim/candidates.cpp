#include "sim/candidates.h"

#if defined(__AVX512F__) && defined(__AVX512VL__)
#include <immintrin.h>
#define WCSPH_SELECT_AVX512 1
#endif

namespace wcsph::sim {
namespace {

template <int D, bool kD2>
std::size_t portable(const std::array<const double*, D>& coords, const double* p,
                     const IndexRange* ranges, std::size_t nranges, double s2, std::uint32_t self,
                     std::uint32_t* dst, double* d2out, std::size_t cnt) {
  const std::size_t cnt0 = cnt;
  for (std::size_t r = 0; r < nranges; ++r) {
    const std::uint32_t b = ranges[r].begin, e = ranges[r].end;
    for (std::uint32_t k = b; k < e; ++k) {
      const double dx = p[0] - coords[0][k], dy = p[1] - coords[1][k];
      double d2 = dx * dx + dy * dy;
      if constexpr (D == 3) {
        const double dz = p[2] - coords[2][k];
        d2 += dz * dz;
      }
      dst[cnt] = k;
      if constexpr (kD2) d2out[cnt - cnt0] = d2;
      cnt += static_cast<std::size_t>((d2 < s2) & (k != self));
    }
  }
  return cnt;
}

#ifdef WCSPH_SELECT_AVX512
template <int D, bool kD2>
std::size_t avx512(const std::array<const double*, D>& coords, const double* p,
                   const IndexRange* ranges, std::size_t nranges, double s2, std::uint32_t self,
                   std::uint32_t* dst, double* d2out, std::size_t cnt) {
  const std::size_t cnt0 = cnt;
  const __m512d px = _mm512_set1_pd(p[0]), py = _mm512_set1_pd(p[1]);
  const __m512d pz = _mm512_set1_pd(D == 3 ? p[2] : 0.0);
  const __m512d lim = _mm512_set1_pd(s2);
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256i me = _mm256_set1_epi32(static_cast<int>(self));
  // locals: the stores below may alias anything, which would reload the array each iteration
  const double* const cx = coords[0];
  const double* const cy = coords[1];
  const double* const cz = coords[D - 1];
  for (std::size_t r = 0; r < nranges; ++r) {
    const std::uint32_t b = ranges[r].begin, e = ranges[r].end;
    for (std::uint32_t k = b; k < e; k += 8) {
      const std::uint32_t rest = e - k;
      const __mmask8 in = static_cast<__mmask8>(_bzhi_u32(0xFFu, rest));  // rest >= 1
      const __m512d dx = _mm512_sub_pd(px, _mm512_maskz_loadu_pd(in, cx + k));
      const __m512d dy = _mm512_sub_pd(py, _mm512_maskz_loadu_pd(in, cy + k));
      __m512d d2 = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
      if constexpr (D == 3) {
        const __m512d dz = _mm512_sub_pd(pz, _mm512_maskz_loadu_pd(in, cz + k));
        d2 = _mm512_add_pd(d2, _mm512_mul_pd(dz, dz));
      }
      const __m256i idx = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(k)), lane);
      const __mmask8 hit = _mm512_mask_cmp_pd_mask(in, d2, lim, _CMP_LT_OQ) &
                           static_cast<__mmask8>(~_mm256_cmpeq_epi32_mask(idx, me));
      // compaction in a register, then a full store (a compress-store to memory is slow on Zen 4)
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst + cnt),
                          _mm256_maskz_compress_epi32(hit, idx));
      if constexpr (kD2) _mm512_storeu_pd(d2out + (cnt - cnt0), _mm512_maskz_compress_pd(hit, d2));
      cnt += static_cast<std::size_t>(__builtin_popcount(hit));
    }
  }
  return cnt;
}
#endif

}  // namespace

template <int D>
std::size_t select_within_portable(const std::array<const double*, D>& coords, const double* p,
                                   const IndexRange* ranges, std::size_t nranges, double s2,
                                   std::uint32_t self, std::uint32_t* dst, double* d2,
                                   std::size_t cnt) {
  return d2 ? portable<D, true>(coords, p, ranges, nranges, s2, self, dst, d2, cnt)
            : portable<D, false>(coords, p, ranges, nranges, s2, self, dst, d2, cnt);
}

template <int D>
std::size_t select_within(const std::array<const double*, D>& coords, const double* p,
                          const IndexRange* ranges, std::size_t nranges, double s2,
                          std::uint32_t self, std::uint32_t* dst, double* d2, std::size_t cnt) {
#ifdef WCSPH_SELECT_AVX512
  return d2 ? avx512<D, true>(coords, p, ranges, nranges, s2, self, dst, d2, cnt)
            : avx512<D, false>(coords, p, ranges, nranges, s2, self, dst, d2, cnt);
#else
  return select_within_portable<D>(coords, p, ranges, nranges, s2, self, dst, d2, cnt);
#endif
}

bool select_within_is_vectorised() {
#ifdef WCSPH_SELECT_AVX512
  return true;
#else
  return false;
#endif
}

#define WCSPH_SELECT_INSTANTIATE(D)                                                               \
  template std::size_t select_within<D>(const std::array<const double*, D>&, const double*,       \
                                        const IndexRange*, std::size_t, double, std::uint32_t,    \
                                        std::uint32_t*, double*, std::size_t);                    \
  template std::size_t select_within_portable<D>(                                                 \
      const std::array<const double*, D>&, const double*, const IndexRange*, std::size_t, double, \
      std::uint32_t, std::uint32_t*, double*, std::size_t);
WCSPH_SELECT_INSTANTIATE(2)
WCSPH_SELECT_INSTANTIATE(3)
#undef WCSPH_SELECT_INSTANTIATE

}  // namespace wcsph::sim
