#pragma once
/// \file atan2_pair.hpp
/// Two atan2 at once: the leg IK's thigh and knee angles (ik.hpp), in the two lanes of one
/// SSE2 register. glibc's atan2 is four of the motion sample's ~270 ns; this does
/// two for the price of about one, with no call and no branch.
///
/// Method, per lane, for finite y and x with |x| + |y| finite (below about 1.8e308):
///  1. First octant: with a = min(|x|, |y|), b = max(|x|, |y|), atan2(|y|, |x|) is atan(a/b)
///     or π/2 − atan(a/b) when |y| > |x|.
///  2. Where a/b > 1/2, atan(a/b) = π/4 + atan((a − b)/(a + b)), so the argument t of the
///     polynomial always has |t| ≤ 1/2. Both cases take one division, and a − b is exact
///     there (Sterbenz), which keeps the error near the split as small as elsewhere. The split
///     is told by a + a > b, exact also for subnormal a and b (0.5 b would round).
///  3. atan(t) = t + t z P(z), z = t², with P of degree 11 fitted by
///     tools/atan_coefficients.py; its error adds 2e-17 relative, 1/6 of an ulp. P is
///     evaluated by Estrin's scheme: a short dependency chain (the lanes run in parallel but
///     each lane's latency is what the IK waits for).
///  4. Each quadrant's angle is an offset (0, π/4, π/2, 3π/4 or π) plus or minus atan(t),
///     with x < 0 told by its sign bit so that −0 counts; then the sign of y. The offset is
///     added as a double and its rounding error, the small parts first, so the sum rounds
///     about once.
/// Results are within 2 ulp of the exact angle (tests/core/test_atan2_pair.cpp, against the long
/// double atan2); glibc's double atan2 is within 1.
/// atan2(±0, +0) = ±0 and atan2(±0, −0) = ±π as in C; infinities, NaN and |x| + |y| beyond the
/// largest double are not handled (the IK's arguments are sines and cosines, at most 1).
///
/// Without SSE2 (GCC and Clang's __SSE2__, MSVC's x64), or with BIPED7_ATAN2_SCALAR defined, it
/// is two calls of std::atan2.

#include <cmath>

#if (defined(__SSE2__) || defined(_M_X64)) && !defined(BIPED7_ATAN2_SCALAR)
#include <emmintrin.h>
#define BIPED7_ATAN2_PAIR_SSE2 1
#endif

namespace biped7 {

#if defined(BIPED7_ATAN2_PAIR_SSE2)
namespace detail::atan2_sse2 {
// P(z) from tools/atan_coefficients.py, lowest degree first.
constexpr double kAtanP[12] = {-0.33333333333333326,  0.199999999999916,    -0.14285714284106285,
                               0.11111110990139533,   -0.09090904370311348, 0.07692198451257941,
                               -0.06665052856794013,  0.058664967492257074, -0.05157516225552972,
                               0.04283578705573422,   -0.02895352123252625, 0.011152908092096216};
// π/4, π/2, 3π/4 and π as a double and the rest: hi + lo is the angle to about 106 bits.
constexpr double kQuarterPiHi = 0.78539816339744828, kQuarterPiLo = 3.061616997868383e-17;
constexpr double kThreeQuarterPiHi = 2.3561944901923448, kThreeQuarterPiLo = 9.1848509936051484e-17;
constexpr double kHalfPiHi = 1.5707963267948966, kHalfPiLo = 6.123233995736766e-17;
constexpr double kPiHi = 3.1415926535897931, kPiLo = 1.2246467991473532e-16;

inline __m128d select(__m128d mask, __m128d if_set, __m128d if_clear) noexcept {
  return _mm_or_pd(_mm_and_pd(mask, if_set), _mm_andnot_pd(mask, if_clear));
}
inline __m128d splat(double v) noexcept { return _mm_set1_pd(v); }
}  // namespace detail::atan2_sse2
#endif

/// atan2(y0, x0) and atan2(y1, x1) in [rad], for finite arguments.
inline void atan2_pair(double y0, double x0, double y1, double x1, double& angle0, double& angle1) noexcept {
#if defined(BIPED7_ATAN2_PAIR_SSE2)
  using namespace detail::atan2_sse2;
  const __m128d y = _mm_set_pd(y1, y0), x = _mm_set_pd(x1, x0);
  const __m128d sign_bit = splat(-0.0);
  const __m128d ax = _mm_andnot_pd(sign_bit, x), ay = _mm_andnot_pd(sign_bit, y);
  // 1. First octant.
  const __m128d swapped = _mm_cmpgt_pd(ay, ax);
  const __m128d a = _mm_min_pd(ax, ay), b = _mm_max_pd(ax, ay);
  // 2. Above 1/2: π/4 + atan((a − b)/(a + b)). b = 0 only at the origin: divide by 1.
  const __m128d upper = _mm_cmpgt_pd(_mm_add_pd(a, a), b);
  const __m128d num = select(upper, _mm_sub_pd(a, b), a);
  __m128d den = select(upper, _mm_add_pd(a, b), b);
  den = select(_mm_cmpeq_pd(den, _mm_setzero_pd()), splat(1.0), den);
  const __m128d t = _mm_div_pd(num, den);
  // 3. atan(t) = t + t z P(z), P by Estrin's scheme.
  const __m128d z = _mm_mul_pd(t, t);
  const __m128d z2 = _mm_mul_pd(z, z);
  const __m128d z4 = _mm_mul_pd(z2, z2);
  const __m128d z8 = _mm_mul_pd(z4, z4);
  const auto pair = [&](int i) { return _mm_add_pd(splat(kAtanP[i]), _mm_mul_pd(splat(kAtanP[i + 1]), z)); };
  const __m128d p0123 = _mm_add_pd(pair(0), _mm_mul_pd(pair(2), z2));
  const __m128d p4567 = _mm_add_pd(pair(4), _mm_mul_pd(pair(6), z2));
  const __m128d p891011 = _mm_add_pd(pair(8), _mm_mul_pd(pair(10), z2));
  const __m128d p = _mm_add_pd(_mm_add_pd(p0123, _mm_mul_pd(p4567, z4)), _mm_mul_pd(p891011, z8));
  const __m128d tail = _mm_mul_pd(_mm_mul_pd(t, z), p);  // t z P(z), small against t
  // 4. With θ = atan(a/b) = [π/4] + t + tail, the angle of (|x|, |y|) is θ, π/2 − θ (swapped),
  // and of (x, |y|) for x < 0 (by its sign bit: −0 counts) π − that: π − θ or π/2 + θ. So it
  // is offset ± (t + tail), with the offset one of 0, π/4, π/2, 3π/4, π and minus where
  // exactly one of swapped and x < 0 holds. The small parts are added first.
  const __m128d x_negative =
      _mm_castsi128_pd(_mm_shuffle_epi32(_mm_srai_epi32(_mm_castpd_si128(x), 31), _MM_SHUFFLE(3, 3, 1, 1)));
  const __m128d flip = _mm_and_pd(_mm_xor_pd(swapped, x_negative), sign_bit);
  const __m128d zero = _mm_setzero_pd();
  const __m128d whole_hi = select(x_negative, select(swapped, splat(kHalfPiHi), splat(kPiHi)),
                                  select(swapped, splat(kHalfPiHi), zero));
  const __m128d whole_lo = select(x_negative, select(swapped, splat(kHalfPiLo), splat(kPiLo)),
                                  select(swapped, splat(kHalfPiLo), zero));
  const __m128d offset_hi =
      select(upper, select(x_negative, splat(kThreeQuarterPiHi), splat(kQuarterPiHi)), whole_hi);
  const __m128d offset_lo =
      select(upper, select(x_negative, splat(kThreeQuarterPiLo), splat(kQuarterPiLo)), whole_lo);
  __m128d r = _mm_add_pd(_mm_add_pd(_mm_add_pd(offset_lo, _mm_xor_pd(tail, flip)), _mm_xor_pd(t, flip)), offset_hi);
  // The sign of y (r ≥ 0 here).
  r = _mm_or_pd(r, _mm_and_pd(sign_bit, y));
  angle0 = _mm_cvtsd_f64(r);
  angle1 = _mm_cvtsd_f64(_mm_unpackhi_pd(r, r));
#else
  angle0 = std::atan2(y0, x0);
  angle1 = std::atan2(y1, x1);
#endif
}

}  // namespace biped7

#undef BIPED7_ATAN2_PAIR_SSE2
