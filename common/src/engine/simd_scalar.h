// The scalar "instruction set" of the pair law (pair_law.h): one lane, a double, and a bool as its mask. The
// scalar loop (pair_forces.cpp) instantiates the law with it; each operation is the plain C++ one, so the loop
// computes exactly what it computes written out by hand. Included by pair_forces.cpp only; internal linkage.
#pragma once

#include <cmath>

namespace wetgran::engine {
namespace {

struct ScalarIsa {
  static constexpr int kWidth = 1;
  using V = double;
  using M = bool;

  static V zero() { return 0.0; }
  static V set1(double a) { return a; }
  static V add(V a, V b) { return a + b; }
  static V sub(V a, V b) { return a - b; }
  static V mul(V a, V b) { return a * b; }
  static V div(V a, V b) { return a / b; }
  static V sqrt(V a) { return std::sqrt(a); }
  static V pow(V a, double b) { return std::pow(a, b); }  // only the scalar loop has a law of any exponent

  static M greater(V a, V b) { return a > b; }
  static M greater_equal(V a, V b) { return a >= b; }
  static M not_greater(V a, V b) { return !(a > b); }  // true also for a NaN
  static M none() { return false; }
  static M either(M a, M b) { return a || b; }
  static M but_not(M a, M b) { return a && !b; }  // a and not b

  static V select(M m, V yes, V no) { return m ? yes : no; }
  // make() where m, else 0; make runs only where m (a square root of a negative number would be a call into libm).
  template <class F>
  static V where(M m, F make) {
    return m ? make() : 0.0;
  }
};

}  // namespace
}  // namespace wetgran::engine
