// exp and log without branches or calls, for loops the compiler should vectorise (the drag
// law over all particles, drag/beetstra.hpp): a library call in a loop keeps it scalar. Our own
// implementations of the textbook methods:
//   exp(x) = 2^k e^r, k = round(x / ln 2), r = x - k ln 2 (ln 2 in two parts, so k ln 2 is
//            exact), e^r by its Taylor series to r^13 (|r| <= ln 2 / 2: truncation < 1e-17);
//   log(x) = e ln 2 + log m, x = m 2^e with m in [sqrt(1/2), sqrt(2)), log m = 2 atanh(f),
//            f = (m - 1)/(m + 1), |f| <= 0.172, the series of atanh to f^23 (truncation < 1e-18),
//            arranged so that m - 1, which is exact, carries the leading term.
// The integer parts use only 64-bit adds, ands, ors and shifts on the bit patterns (AVX2 has no
// double <-> int64 conversion): k is read from the bits of x/ln2 + 1.5 2^52, and the exponent
// e is turned into a double through the bits of 2^52 + e.
// Domain and rounding (tests/unit/core/batch_math_test.cpp measures the errors against libm):
//   exp: any x; results below the normal range (x < -708.39) are flushed to +0, x > 709.78 gives
//        +inf, NaN gives NaN;
//   log: x >= DBL_MIN (normal numbers), +0 gives -inf, x < 0 or NaN gives NaN, +inf gives +inf;
//        a subnormal x is not handled (its log is then off by up to 52 ln 2).
#pragma once

#include <fluidbed/core/types.hpp>
#include <fluidbed/core/vector_options.hpp>

#include <cstdint>
#include <cstring>
#include <limits>


namespace fluidbed::batch_math {

namespace detail {
FLUIDBED_VECTOR_OPTIONS inline std::uint64_t bits(real x) {
  std::uint64_t u;
  std::memcpy(&u, &x, sizeof u);
  return u;
}
FLUIDBED_VECTOR_OPTIONS inline real from_bits(std::uint64_t u) {
  real x;
  std::memcpy(&x, &u, sizeof x);
  return x;
}
constexpr real ln2_hi = 6.93147180369123816490e-01;  // ln 2 to 32 bits: k ln2_hi is exact for |k| < 2^20
constexpr real ln2_lo = 1.90821492927058770002e-10;  // ln 2 - ln2_hi
constexpr real shift = 6755399441055744.0;           // 1.5 2^52: x + shift rounds x to an integer
constexpr real two52 = 4503599627370496.0;           // 2^52
}  // namespace detail

FLUIDBED_VECTOR_OPTIONS inline real exp(real x) {
  using namespace detail;
  constexpr real log2e = 1.44269504088896338700e+00;
  // Beyond these the result is +inf or below the normal range; inside, k fits the exponent field.
  constexpr real high = 709.782712893383973096, low = -708.396418532264106224;
  const real xc = x > high ? high : (x < low ? low : x);  // keeps k in range (the result is selected below)
  const real t = xc * log2e + shift;
  const real k = t - shift;
  const real r = (xc - k * ln2_hi) - k * ln2_lo;
  // e^r = sum r^n / n!, Horner from n = 13.
  real p = 1.0 / 6227020800.0;
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  // 2^k: k + 1023 in the exponent field; k is the low bits of t (two's complement). k reaches
  // 1024 just below `high`, so a positive k is applied as 2^(k-1) 2 (both exact scalings).
  const bool positive = xc > 0.0;
  const std::uint64_t biased = bits(t) - bits(shift) + (positive ? 1022 : 1023);
  const real scaled = (p * from_bits(biased << 52)) * (positive ? 2.0 : 1.0);
  const real inf = std::numeric_limits<real>::infinity();
  return x > high ? inf : (x < low ? 0.0 : (x == x ? scaled : x));
}

FLUIDBED_VECTOR_OPTIONS inline real log(real x) {
  using namespace detail;
  constexpr real sqrt2 = 1.41421356237309504880;
  const std::uint64_t u = bits(x);
  real m = from_bits((u & 0x000FFFFFFFFFFFFFull) | 0x3FF0000000000000ull);  // [1, 2)
  real e = (from_bits((u >> 52) | 0x4330000000000000ull) - two52) - 1023.0;  // biased exponent - bias
  const bool high = m > sqrt2;
  m = high ? 0.5 * m : m;
  e = high ? e + 1.0 : e;
  // With g = m - 1 (exact) and f = g/(2 + g): log m = 2 atanh(f) = 2f + f R, R = 2 sum_{j>=1}
  // z^j/(2j + 1), z = f^2; and 2f = g - f g, so log m = g - f (g - R): the leading term g is
  // exact and the rounded part is O(g^2/2), which keeps the error near half an ulp.
  const real g = m - 1.0;
  const real f = g / (2.0 + g);
  const real z = f * f;
  real R = 2.0 / 23.0;  // Horner from j = 11
  R = R * z + 2.0 / 21.0;
  R = R * z + 2.0 / 19.0;
  R = R * z + 2.0 / 17.0;
  R = R * z + 2.0 / 15.0;
  R = R * z + 2.0 / 13.0;
  R = R * z + 2.0 / 11.0;
  R = R * z + 2.0 / 9.0;
  R = R * z + 2.0 / 7.0;
  R = R * z + 2.0 / 5.0;
  R = R * z + 2.0 / 3.0;
  R = R * z;
  const real value = e * ln2_hi + (g - (f * (g - R) - e * ln2_lo));
  const real inf = std::numeric_limits<real>::infinity();
  const real nan = std::numeric_limits<real>::quiet_NaN();
  return x > 0.0 ? (x < inf ? value : x) : (x == 0.0 ? -inf : nan);
}

}  // namespace fluidbed::batch_math
