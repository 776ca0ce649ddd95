// cos(2 pi u) for u in [0, 1] -- the cosine field's cos(2 pi x / L) at u = x / L -- in a fixed sequence of
// IEEE additions and multiplications, with no call into the maths library: the same bits on every CPU, every
// libm and every instruction set a loop of it is compiled for (no fused multiply-add: the files that use it
// are compiled with -ffp-contract=off, common/CMakeLists.txt).
//
// Range reduction, exact or with one rounding: a = min(u, 1 - u) in [0, 1/2] (1 - u is exact for u >= 1/2),
// so cos(2 pi u) = cos(2 pi a) = sin(2 pi w) with w = 1/4 - a in [-1/4, 1/4], t = 2 pi w in [-pi/2, pi/2].
// sin t is its Taylor series through t^21 (Horner's rule in t^2); the first term left out, t^23 / 23!, is
// below 1.3e-18 on that range. The largest error against the exact cosine, over 2^24 + 1 evenly spaced u and
// every double near 0, 1/4, 1/2, 3/4 and 1, is kPeriodicCosineMaxError (tests/engine/test_cosine_field.cpp).
#pragma once

#include <algorithm>

namespace wetgran::engine {

// The stated bound on |periodic_cosine(u) - cos(2 pi u)| (absolute; the tests check it).
inline constexpr double kPeriodicCosineMaxError = 4e-16;

inline double periodic_cosine(double u) {
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  // (-1)^k / (2k + 1)!, k = 1 .. 10
  constexpr double c3 = -1.0 / 6.0, c5 = 1.0 / 120.0, c7 = -1.0 / 5040.0, c9 = 1.0 / 362880.0,
                   c11 = -1.0 / 39916800.0, c13 = 1.0 / 6227020800.0, c15 = -1.0 / 1307674368000.0,
                   c17 = 1.0 / 355687428096000.0, c19 = -1.0 / 121645100408832000.0,
                   c21 = 1.0 / 51090942171709440000.0;
  const double a = std::min(u, 1.0 - u);
  const double t = (0.25 - a) * kTwoPi;
  const double z = t * t;
  double q = c21;
  q = q * z + c19;
  q = q * z + c17;
  q = q * z + c15;
  q = q * z + c13;
  q = q * z + c11;
  q = q * z + c9;
  q = q * z + c7;
  q = q * z + c5;
  q = q * z + c3;
  return t + t * (z * q);
}

}  // namespace wetgran::engine
