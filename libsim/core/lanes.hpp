#pragma once
// Eight doubles side by side (AVX-512), for a kernel that evaluates one
// formula for eight disks at once, and the few functions a formula written
// over a number type needs, for double and for Lanes8 alike: pick (a select
// that keeps the comparison as written), abs, copysign, sqrt, floor, min_of.
// Every lane is the IEEE operation the scalar code does (no contraction, the
// same comparisons, signed zeros and NaN handled as the scalar expressions
// handle them), so a kernel over Lanes8 gives each disk the bits a loop over
// double gives it.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#if defined(__AVX512F__) && defined(__AVX512DQ__) && defined(__AVX512VL__)
#include <immintrin.h>
#define GRANFLOW_LANES8 1
#else
#define GRANFLOW_LANES8 0
#endif

namespace granflow::sim {

// The scalar forms, so that formulas written over a number type read the same for double.
inline double pick(bool c, double if_true, double if_false) { return c ? if_true : if_false; }
// std::min's value (b < a ? b : a): NaN and the zeros' signs as std::min gives them.
inline double min_of(double a, double b) { return std::min(a, b); }

#if GRANFLOW_LANES8
struct Mask8 {
  __mmask8 m;
};
inline Mask8 operator&(Mask8 a, Mask8 b) { return {static_cast<__mmask8>(a.m & b.m)}; }
inline Mask8 operator|(Mask8 a, Mask8 b) { return {static_cast<__mmask8>(a.m | b.m)}; }
inline bool any(Mask8 a) { return a.m != 0; }
inline int count(Mask8 a) { return __builtin_popcount(a.m); }

struct Lanes8 {
  __m512d v;
  Lanes8() = default;
  Lanes8(__m512d x) : v(x) {}                        // NOLINT: a register is a Lanes8
  explicit Lanes8(double d) : v(_mm512_set1_pd(d)) {}  // explicit: a double never turns into lanes unseen
  static Lanes8 load(const double* p) { return _mm512_loadu_pd(p); }
  void store(double* p) const { _mm512_storeu_pd(p, v); }
  // The lanes of `live` read from p (the others 0, their memory not touched:
  // a block at the end of the arrays); stored where `where` is set.
  static Lanes8 load(const double* p, Mask8 live);
  void store(double* p, Mask8 where) const;
};
inline Lanes8 Lanes8::load(const double* p, Mask8 live) { return _mm512_maskz_loadu_pd(live.m, p); }
inline void Lanes8::store(double* p, Mask8 where) const { _mm512_mask_storeu_pd(p, where.m, v); }
// The first k lanes (k <= 8).
inline Mask8 first_lanes(std::size_t k) { return {static_cast<__mmask8>((1u << k) - 1u)}; }
inline Lanes8 operator+(Lanes8 a, Lanes8 b) { return _mm512_add_pd(a.v, b.v); }
inline Lanes8 operator-(Lanes8 a, Lanes8 b) { return _mm512_sub_pd(a.v, b.v); }
inline Lanes8 operator*(Lanes8 a, Lanes8 b) { return _mm512_mul_pd(a.v, b.v); }
inline Lanes8 operator/(Lanes8 a, Lanes8 b) { return _mm512_div_pd(a.v, b.v); }
// A formula's constants (k_n * overlap, d - r, 1 / r): the constant in every lane.
inline Lanes8 operator+(double a, Lanes8 b) { return Lanes8(a) + b; }
inline Lanes8 operator+(Lanes8 a, double b) { return a + Lanes8(b); }
inline Lanes8 operator-(double a, Lanes8 b) { return Lanes8(a) - b; }
inline Lanes8 operator-(Lanes8 a, double b) { return a - Lanes8(b); }
inline Lanes8 operator*(double a, Lanes8 b) { return Lanes8(a) * b; }
inline Lanes8 operator*(Lanes8 a, double b) { return a * Lanes8(b); }
inline Lanes8 operator/(double a, Lanes8 b) { return Lanes8(a) / b; }
inline Lanes8 operator/(Lanes8 a, double b) { return a / Lanes8(b); }
inline Lanes8 operator-(Lanes8 a) { return _mm512_xor_pd(a.v, _mm512_set1_pd(-0.0)); }  // the sign bit, as -x
// Ordered and quiet, as C's comparisons: false where either side is NaN.
inline Mask8 operator<(Lanes8 a, Lanes8 b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_LT_OQ)}; }
inline Mask8 operator<=(Lanes8 a, Lanes8 b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_LE_OQ)}; }
inline Mask8 operator<(Lanes8 a, double b) { return a < Lanes8(b); }
inline Mask8 operator<(double a, Lanes8 b) { return Lanes8(a) < b; }
inline Lanes8 pick(Mask8 c, Lanes8 if_true, Lanes8 if_false) { return _mm512_mask_blend_pd(c.m, if_false.v, if_true.v); }
// The all-lanes forms below are written as merges into a defined source
// (mask 0xff): GCC 12 warns that the unmasked intrinsics' undefined source
// "may be used uninitialized"; the instruction is the same.
inline Lanes8 sqrt(Lanes8 a) { return _mm512_mask_sqrt_pd(a.v, 0xff, a.v); }  // correctly rounded, as std::sqrt
inline Lanes8 abs(Lanes8 a) { return _mm512_abs_pd(a.v); }    // the sign bit cleared, as std::abs
inline Lanes8 copysign(Lanes8 mag, Lanes8 sgn) {
  const __m512d sign = _mm512_set1_pd(-0.0);
  return _mm512_or_pd(_mm512_andnot_pd(sign, mag.v), _mm512_and_pd(sign, sgn.v));
}
inline Lanes8 floor(Lanes8 a) {
  return _mm512_mask_roundscale_pd(a.v, 0xff, a.v, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
}
inline Lanes8 min_of(Lanes8 a, Lanes8 b) { return pick(b < a, b, a); }  // std::min's rule, lane by lane
inline Lanes8 min_of(Lanes8 a, double b) { return min_of(a, Lanes8(b)); }

// Eight 64-bit integers: their low halves as eight 32-bit ones (truncation);
// eight 32-bit ones widened without sign; shifts of each 64-bit lane by 32.
inline __m256i low_halves(__m512i a) { return _mm512_mask_cvtepi64_epi32(_mm256_setzero_si256(), 0xff, a); }
inline __m512i widen_unsigned(__m256i a) { return _mm512_mask_cvtepu32_epi64(_mm512_setzero_si512(), 0xff, a); }
inline __m512i high_to_low(__m512i a) { return _mm512_mask_srli_epi64(a, 0xff, a, 32); }
inline __m512i low_to_high(__m512i a) { return _mm512_mask_slli_epi64(a, 0xff, a, 32); }
#endif

}  // namespace granflow::sim
