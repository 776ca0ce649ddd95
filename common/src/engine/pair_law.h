// The pair force law, written once: the reach test, the repulsion F = C_ij delta^alpha (hertz_repulsion.h),
// the capillary bridge's formation and its force F_c (capillary_bridge.h), and the force on the partner, for
// one pair or a vector of pairs. A template over the instruction set Isa, whose lanes are pairs: the scalar
// loop instantiates it with ScalarIsa (simd_scalar.h), the vector kernels with Avx2Isa and Avx512Isa
// (simd_avx2.h, simd_avx512.h, through the one sweep driver of pair_sweep.h). Every lane does the same IEEE
// operations in the same order, and no file that compiles it fuses a multiply-add (-ffp-contract=off), so each
// instantiation gives the scalar loop's bits; the scalar loop's branches are the vectors' masks.
// Included by files compiled for different instruction sets: what it defines has internal linkage
// (pair_chunk.h).
#pragma once

namespace wetgran::engine {
namespace {

// C_ij delta^alpha, evaluated only for delta > 0.
struct HertzPow {  // alpha = 3/2: (C_ij delta) sqrt(delta), no pow
  template <class Isa>
  static typename Isa::V force(typename Isa::V cij, typename Isa::V delta, double) {
    return Isa::mul(Isa::mul(cij, delta), Isa::sqrt(delta));
  }
};
struct LinearPow {  // alpha = 1: the harmonic repulsion of the FIRE packing
  template <class Isa>
  static typename Isa::V force(typename Isa::V cij, typename Isa::V delta, double) {
    return Isa::mul(cij, delta);
  }
};
struct GeneralPow {  // any alpha: the scalar loop only (ScalarIsa::pow)
  template <class Isa>
  static typename Isa::V force(typename Isa::V cij, typename Isa::V delta, double alpha) {
    return Isa::mul(cij, Isa::pow(delta, alpha));
  }
};

// kWet: bridges exist; kForms: a touching pair without a bridge forms one (the force evaluation of a step;
// not when only energies or contacts are read).
template <class Isa, class Pow, bool kWet, bool kForms>
class PairLaw {
 public:
  using V = typename Isa::V;
  using M = typename Isa::M;

  // What the law gives for an interacting pair: f, the force of the owner i on the partner j along e_ij
  // (+ repulsive, - attractive), (ex, ey) = (f / r) (dx, dy), the force on j; the overlap delta =
  // R_i + R_j - r, whether delta > 0, whether a bridge holds after this evaluation, whether it formed in it.
  struct Pair {
    V f, ex, ey, delta;
    M overlap, held, forms;
  };

  PairLaw(double alpha, double rupture_gap, double bridge_force)
      : alpha_(alpha), zero_(Isa::zero()), gap_(Isa::set1(rupture_gap)), bridge_force_(Isa::set1(bridge_force)) {}

  // Whether a pair at squared distance r2, contact distance R_i + R_j and bridge flag `bridged` (before this
  // evaluation) interacts: r2 <= reach^2, reach = R_i + R_j, plus s_c while bridged. A NaN interacts, so that
  // it reaches the forces and the guards. A bridged pair that does not interact ruptures.
  M reaches(V r2, V contact, M bridged) const {
    const V reach = kWet ? Isa::select(bridged, Isa::add(contact, gap_), contact) : contact;
    return Isa::not_greater(r2, Isa::mul(reach, reach));
  }

  // An interacting pair: separation (dx, dy) = r_j - r_i (minimum image), r2 = dx^2 + dy^2, contact
  // distance, C_ij, bridge flag before this evaluation.
  Pair evaluate(V dx, V dy, V r2, V contact, V cij, M bridged) const {
    const V r = Isa::sqrt(r2);
    const V delta = Isa::sub(contact, r);
    const M overlap = Isa::greater(delta, zero_);
    V f = Isa::where(overlap, [&] { return Pow::template force<Isa>(cij, delta, alpha_); });
    M held = Isa::none(), forms = Isa::none();
    if constexpr (kWet) {
      held = bridged;
      if constexpr (kForms) {  // touching (r <= R_i + R_j) and not bridged: a bridge forms
        forms = Isa::but_not(Isa::greater_equal(delta, zero_), bridged);
        held = Isa::either(bridged, forms);
      }
      f = Isa::select(held, Isa::sub(f, bridge_force_), f);
    }
    const V f_over_r = Isa::div(f, r);
    return {f, Isa::mul(f_over_r, dx), Isa::mul(f_over_r, dy), delta, overlap, held, forms};
  }

 private:
  double alpha_;
  V zero_, gap_, bridge_force_;
};

}  // namespace
}  // namespace wetgran::engine
