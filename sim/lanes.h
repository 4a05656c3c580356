// V8: eight doubles with the scalar operators, behind one type. The pair loops run the kernels
// (kernels.h) and the pair formulas on it by the same operations in the same order as on one
// double, so every lane equals the scalar result bitwise. Two implementations with one interface:
// AVX-512 registers where the build has them (WCSPH_SIMD=avx512, or auto on such a machine), and
// a portable array of eight doubles everywhere else; no pass needs to know which.
// The interface: splat / load / load_first / store, + - * /, unary -, abs, sqrt, the masks
// first_lanes / < / any / keep, lane_sum, and transpose_load8 (the gather of eight records).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "sim/reduction.h"

#if defined(__AVX512F__) && defined(__AVX512DQ__)
#include <immintrin.h>
#define WCSPH_LANES_AVX512 1
#endif

namespace wcsph::sim {

#ifdef WCSPH_LANES_AVX512
// True where V8 is a register: the pair loops then gather neighbours into it by default.
inline constexpr bool kNativeLanes = true;

struct V8 {
  __m512d v;
};
struct Mask8 {
  __mmask8 m;
};
inline V8 splat(double a) {
  return {_mm512_set1_pd(a)};
}
inline V8 load(const double* p) {  // p 64-byte aligned
  return {_mm512_load_pd(p)};
}
inline V8 load_first(const double* p, std::uint32_t n) {  // lanes n.. are zero, not read
  return {_mm512_maskz_loadu_pd(static_cast<__mmask8>(_bzhi_u32(0xFFu, n)), p)};
}
inline void store(double* p, V8 a) {  // p 64-byte aligned
  _mm512_store_pd(p, a.v);
}
inline V8 operator+(V8 a, V8 b) {
  return {_mm512_add_pd(a.v, b.v)};
}
inline V8 operator-(V8 a, V8 b) {
  return {_mm512_sub_pd(a.v, b.v)};
}
inline V8 operator*(V8 a, V8 b) {
  return {_mm512_mul_pd(a.v, b.v)};
}
inline V8 operator/(V8 a, V8 b) {
  return {_mm512_div_pd(a.v, b.v)};
}
// -x flips the sign bit
inline V8 operator-(V8 a) {
  return {_mm512_xor_pd(a.v, _mm512_set1_pd(-0.0))};
}
inline V8 abs(V8 a) {
  return {_mm512_abs_pd(a.v)};
}
// the zero-masked form with a full mask: the plain one trips GCC 12's -Wmaybe-uninitialized
inline V8 sqrt(V8 a) {
  return {_mm512_maskz_sqrt_pd(0xFF, a.v)};
}
inline Mask8 first_lanes(std::uint32_t n) {  // lanes 0 .. n - 1
  return {static_cast<__mmask8>(_bzhi_u32(0xFFu, n))};
}
inline Mask8 operator<(V8 a, V8 b) {
  return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_LT_OQ)};
}
inline bool any(Mask8 m) {
  return m.m != 0;
}
inline V8 keep(Mask8 m, V8 a) {  // a where m, else 0
  return {_mm512_maskz_mov_pd(m.m, a.v)};
}

// Eight records of eight doubles (at base + 8 idx[k], 64-byte aligned) as eight registers, one
// per field: field[f] lane k = base[8 idx[k] + f].
inline void transpose_load8(const double* base, const std::uint32_t* idx, V8 field[8]) {
  __m512d r[8];
  for (int k = 0; k < 8; ++k) r[k] = _mm512_load_pd(base + 8 * static_cast<std::size_t>(idx[k]));
  __m512d t[8], u[8];
  // the zero-masked forms with a full mask: the plain ones trip GCC 12's -Wmaybe-uninitialized
  const __mmask8 all = 0xFF;
  for (int k = 0; k < 4; ++k) {
    t[2 * k] = _mm512_maskz_unpacklo_pd(all, r[2 * k], r[2 * k + 1]);
    t[2 * k + 1] = _mm512_maskz_unpackhi_pd(all, r[2 * k], r[2 * k + 1]);
  }
  const __m512i lo = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13);
  const __m512i hi = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  for (int h = 0; h < 2; ++h)  // records 0-3 (h = 0) and 4-7 (h = 1)
    for (int k = 0; k < 2; ++k) {
      u[4 * h + k] = _mm512_permutex2var_pd(t[4 * h + k], lo, t[4 * h + 2 + k]);
      u[4 * h + 2 + k] = _mm512_permutex2var_pd(t[4 * h + k], hi, t[4 * h + 2 + k]);
    }
  // field f of the eight records: u[f % 4] (records 0-3) and u[4 + f % 4] (4-7), 256-bit half f / 4
  for (int k = 0; k < 4; ++k) {
    field[k] = {_mm512_maskz_shuffle_f64x2(all, u[k], u[4 + k], 0x44)};
    field[4 + k] = {_mm512_maskz_shuffle_f64x2(all, u[k], u[4 + k], 0xEE)};
  }
}

#else
inline constexpr bool kNativeLanes = false;

struct alignas(64) V8 {
  double v[8];
};
struct Mask8 {
  std::uint32_t m;
};
inline V8 splat(double a) {
  V8 r;
  for (int l = 0; l < 8; ++l) r.v[l] = a;
  return r;
}
inline V8 load(const double* p) {
  V8 r;
  for (int l = 0; l < 8; ++l) r.v[l] = p[l];
  return r;
}
inline V8 load_first(const double* p, std::uint32_t n) {
  V8 r;
  for (std::uint32_t l = 0; l < 8; ++l) r.v[l] = l < n ? p[l] : 0.0;
  return r;
}
inline void store(double* p, V8 a) {
  for (int l = 0; l < 8; ++l) p[l] = a.v[l];
}
template <class Op>
inline V8 lanewise(V8 a, V8 b, Op op) {
  V8 r;
  for (int l = 0; l < 8; ++l) r.v[l] = op(a.v[l], b.v[l]);
  return r;
}
inline V8 operator+(V8 a, V8 b) {
  return lanewise(a, b, [](double x, double y) { return x + y; });
}
inline V8 operator-(V8 a, V8 b) {
  return lanewise(a, b, [](double x, double y) { return x - y; });
}
inline V8 operator*(V8 a, V8 b) {
  return lanewise(a, b, [](double x, double y) { return x * y; });
}
inline V8 operator/(V8 a, V8 b) {
  return lanewise(a, b, [](double x, double y) { return x / y; });
}
inline V8 operator-(V8 a) {
  for (int l = 0; l < 8; ++l) a.v[l] = -a.v[l];
  return a;
}
inline V8 abs(V8 a) {
  for (int l = 0; l < 8; ++l) a.v[l] = std::abs(a.v[l]);
  return a;
}
inline V8 sqrt(V8 a) {
  for (int l = 0; l < 8; ++l) a.v[l] = std::sqrt(a.v[l]);
  return a;
}
inline Mask8 first_lanes(std::uint32_t n) {
  return {n >= 8 ? 0xFFu : (1u << n) - 1u};
}
inline Mask8 operator<(V8 a, V8 b) {
  Mask8 m{0};
  for (int l = 0; l < 8; ++l) m.m |= static_cast<std::uint32_t>(a.v[l] < b.v[l]) << l;
  return m;
}
inline bool any(Mask8 m) {
  return m.m != 0;
}
inline V8 keep(Mask8 m, V8 a) {
  for (int l = 0; l < 8; ++l) a.v[l] = (m.m >> l) & 1u ? a.v[l] : 0.0;
  return a;
}
inline void transpose_load8(const double* base, const std::uint32_t* idx, V8 field[8]) {
  for (int k = 0; k < 8; ++k) {
    const double* r = base + 8 * static_cast<std::size_t>(idx[k]);
    for (int f = 0; f < 8; ++f) field[f].v[k] = r[f];
  }
}
#endif

static_assert(sizeof(V8) == kLanes * sizeof(double), "V8 holds one partial sum per lane");

// The mixed forms: a double operand is splat to all lanes (the same operation per lane).
inline V8 operator+(double a, V8 b) {
  return splat(a) + b;
}
inline V8 operator-(double a, V8 b) {
  return splat(a) - b;
}
inline V8 operator*(double a, V8 b) {
  return splat(a) * b;
}
inline V8 operator/(double a, V8 b) {
  return splat(a) / b;
}
inline V8 operator+(V8 a, double b) {
  return a + splat(b);
}
inline V8 operator-(V8 a, double b) {
  return a - splat(b);
}
inline V8 operator*(V8 a, double b) {
  return a * splat(b);
}
inline V8 operator/(V8 a, double b) {
  return a / splat(b);
}
inline Mask8 operator<(V8 a, double b) {
  return a < splat(b);
}
inline V8 zero8() {
  return splat(0.0);
}
inline V8 positive_part(V8 a) {
  return 0.5 * (a + abs(a));
}
inline V8 negative_part(V8 a) {
  return 0.5 * (a - abs(a));
}
// The lanes combined in lane_sum's fixed tree.
inline double lane_sum(V8 a) {
  alignas(64) double t[kLanes];
  store(t, a);
  return lane_sum(t);
}

}  // namespace wcsph::sim
