#include "engine/pair_forces.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace wetgran::engine {

namespace {

void check_range(const Particles& p, int begin, int end) {
  if (begin % NeighborList::kBlock != 0 || (end % NeighborList::kBlock != 0 && end != p.size()))
    throw std::logic_error("PairForces: disk range [" + std::to_string(begin) + ", " + std::to_string(end) +
                           ") does not start and end on list blocks");
}

}  // namespace

PairForces::PairForces(HertzRepulsion repulsion, CapillaryBridge bridge, bool wet, PairKernel kernel)
    : rep_(repulsion), bridge_(bridge), wet_(wet), hertz_(repulsion.alpha == 1.5), linear_(repulsion.alpha == 1.0) {
  set_kernel(kernel);
}

void PairForces::set_kernel(PairKernel kernel) {
  if (!pair_kernel_supported(kernel))
    throw std::invalid_argument("pair kernel '" + std::string(pair_kernel_name(kernel)) +
                                "': this CPU cannot run it");
  kernel_ = kernel;
  sweep_ = nullptr;
  if (!hertz_ && !linear_) return;
  if (kernel == PairKernel::Avx2) sweep_ = pair_sweep_avx2;
  if (kernel == PairKernel::Avx512) sweep_ = pair_sweep_avx512;
}

// The running sums of a sweep, kept in locals (registers) while the loop runs.
struct PairForces::Acc {
  double wxx, wxy, wyy, max_ov, elastic, capillary;
  std::int64_t formations, ruptures;
  explicit Acc(const PairSums& s)
      : wxx(s.wxx), wxy(s.wxy), wyy(s.wyy), max_ov(s.max_overlap), elastic(s.elastic), capillary(s.capillary),
        formations(s.formations), ruptures(s.ruptures) {}
  void store(PairSums& s) const {
    s.wxx = wxx;
    s.wxy = wxy;
    s.wyy = wyy;
    s.max_overlap = max_ov;
    s.elastic = elastic;
    s.capillary = capillary;
    s.formations = formations;
    s.ruptures = ruptures;
  }
};

// One listed pair: separation (dx, dy) = r_j - r_i (minimum image), contact distance R_i + R_j, the
// owner's stiffness row and the partner's species (read only on overlap), the bridge flag (updated
// through bridged_k when kForces). Returns false when the pair does not interact;
// else f (force of i on j along e_ij) and (ex, ey), the force on j. Also counts and sums into a.
template <class Pow, bool kWet, bool kEnergy, bool kForces>
inline bool PairForces::interact(double dx, double dy, double contact, const double* ci, const std::uint8_t* sj,
                                 const std::uint8_t* bflag_k, std::uint8_t* bridged_k, Acc& a, double& f, double& ex,
                                 double& ey) const {
  const double r2 = dx * dx + dy * dy;
  bool b = kWet && *bflag_k;
  const double reach = b ? contact + bridge_.rupture_gap : contact;
  if (r2 > reach * reach) {
    if (b) {  // gap beyond s_c: the bridge ruptures and takes eps with it
      if constexpr (kForces) *bridged_k = 0;
      ++a.ruptures;
    }
    return false;
  }
  const double r = std::sqrt(r2);
  const double delta = contact - r;
  f = 0.0;
  if (delta > 0.0) {
    const double cij = ci[*sj];
    f = Pow::force(cij, delta, rep_.alpha);
    a.max_ov = std::max(a.max_ov, delta);
    if constexpr (kEnergy) a.elastic += rep_.energy(cij, delta);
  }
  if constexpr (kWet) {
    if constexpr (kForces) {
      if (!b && delta >= 0.0) {  // touching (r <= R_i + R_j): a bridge forms
        b = true;
        *bridged_k = 1;
        ++a.formations;
      }
    }
    if (b) {
      f -= bridge_.force;
      if constexpr (kEnergy) a.capillary += bridge_.energy(-delta);
    }
  }
  const double f_over_r = f / r;
  ex = f_over_r * dx;
  ey = f_over_r * dy;
  a.wxx += ex * dx;
  a.wxy += ex * dy;
  a.wyy += ey * dy;
  return true;
}

template <class Pow, bool kWet, bool kEnergy, bool kForces, bool kCollect>
void PairForces::loop(const Particles& p, const LeesEdwardsBox& box, const NeighborList& nl, double* fx, double* fy,
                      std::uint8_t* bridged, std::vector<ContactRecord>* out, int begin, int end, PairSums& s) const {
  check_range(p, begin, end);
  const double* x = p.x.data();
  const double* y = p.y.data();
  const double* rad = p.radius.data();
  const std::uint8_t* sp = p.species.data();
  const std::int32_t* owner = nl.owner.data();
  const std::int32_t* partner = nl.partner.data();
  const std::uint8_t* bflag = nl.bridged.data();
  // Continue the caller's running sums, so that a sweep in blocks adds in the same order as one loop.
  Acc a(s);
  // One flat pass over the pairs in list order (neighbor_list.h: why this order, and no loop per owner).
  for (int k = nl.pairs_begin(begin), k_end = nl.pairs_end(end); k < k_end; ++k) {
    const int i = owner[k], j = partner[k];
    double dx = x[j] - x[i], dy = y[j] - y[i];
    box.min_image(dx, dy);
    double f, ex, ey;
    if (!interact<Pow, kWet, kEnergy, kForces>(dx, dy, rad[i] + rad[j], rep_.c[sp[i]], sp + j, bflag + k,
                                                kForces ? bridged + k : nullptr, a, f, ex, ey))
      continue;
    if constexpr (kForces) {
      fx[i] -= ex;
      fy[i] -= ey;
      fx[j] += ex;
      fy[j] += ey;
    }
    if constexpr (kCollect) out->push_back({i, j, f});
  }
  a.store(s);
}

void PairForces::chunked_sweep(const Particles& p, const LeesEdwardsBox& box, const NeighborList& nl, double* fx,
                               double* fy, std::uint8_t* bridged, int begin, int end, PairSums& s) const {
  check_range(p, begin, end);
  const PairSweepInput in{p.x.data(),
                          p.y.data(),
                          p.radius.data(),
                          p.species.data(),
                          nl.owner.data(),
                          nl.partner.data(),
                          bridged,
                          fx,
                          fy,
                          {{rep_.c[0][0], rep_.c[0][1]}, {rep_.c[1][0], rep_.c[1][1]}},
                          box.L(),
                          0.5 * box.L(),
                          box.offset(),
                          bridge_.rupture_gap,
                          bridge_.force,
                          wet_,
                          hertz_};
  PairSweepSums sums{s.wxx, s.wxy, s.wyy, s.max_overlap, s.formations, s.ruptures};
  sweep_(in, nl.pairs_begin(begin), nl.pairs_end(end), sums);
  s.wxx = sums.wxx;
  s.wxy = sums.wxy;
  s.wyy = sums.wyy;
  s.max_overlap = sums.max_overlap;
  s.formations = sums.formations;
  s.ruptures = sums.ruptures;
}

template <bool kEnergy, bool kForces, bool kCollect>
PairSums PairForces::dispatch(const Particles& p, const LeesEdwardsBox& box, const NeighborList& nl, double* fx,
                              double* fy, std::uint8_t* bridged, std::vector<ContactRecord>* out) const {
  PairSums s;
  dispatch_range<kEnergy, kForces, kCollect>(p, box, nl, fx, fy, bridged, out, 0, p.size(), s);
  return s;
}

template <bool kEnergy, bool kForces, bool kCollect>
void PairForces::dispatch_range(const Particles& p, const LeesEdwardsBox& box, const NeighborList& nl, double* fx,
                                double* fy, std::uint8_t* bridged, std::vector<ContactRecord>* out, int begin, int end,
                                PairSums& s) const {
  if constexpr (kForces && !kEnergy && !kCollect) {
    if (sweep_) return chunked_sweep(p, box, nl, fx, fy, bridged, begin, end, s);
  }
  if (hertz_) {
    return wet_ ? loop<PowHertz, true, kEnergy, kForces, kCollect>(p, box, nl, fx, fy, bridged, out, begin, end, s)
                : loop<PowHertz, false, kEnergy, kForces, kCollect>(p, box, nl, fx, fy, bridged, out, begin, end, s);
  }
  if (linear_) {
    return wet_ ? loop<PowLinear, true, kEnergy, kForces, kCollect>(p, box, nl, fx, fy, bridged, out, begin, end, s)
                : loop<PowLinear, false, kEnergy, kForces, kCollect>(p, box, nl, fx, fy, bridged, out, begin, end, s);
  }
  return wet_ ? loop<PowGeneral, true, kEnergy, kForces, kCollect>(p, box, nl, fx, fy, bridged, out, begin, end, s)
              : loop<PowGeneral, false, kEnergy, kForces, kCollect>(p, box, nl, fx, fy, bridged, out, begin, end, s);
}

PairSums PairForces::compute(Particles& p, const LeesEdwardsBox& box, NeighborList& nl, bool with_energy) const {
  std::fill(p.fx.begin(), p.fx.end(), 0.0);
  std::fill(p.fy.begin(), p.fy.end(), 0.0);
  if (with_energy) return dispatch<true, true, false>(p, box, nl, p.fx.data(), p.fy.data(), nl.bridged.data(), nullptr);
  return dispatch<false, true, false>(p, box, nl, p.fx.data(), p.fy.data(), nl.bridged.data(), nullptr);
}

void PairForces::add_forces(Particles& p, const LeesEdwardsBox& box, NeighborList& nl, int begin, int end,
                            PairSums& acc) const {
  add_forces(p, box, nl, begin, end, p.fx.data(), p.fy.data(), acc);
}

void PairForces::add_forces(const Particles& p, const LeesEdwardsBox& box, NeighborList& nl, int begin, int end,
                            double* fx, double* fy, PairSums& acc) const {
  dispatch_range<false, true, false>(p, box, nl, fx, fy, nl.bridged.data(), nullptr, begin, end, acc);
}

PairSums PairForces::energy_only(const Particles& p, const LeesEdwardsBox& box, const NeighborList& nl) const {
  return dispatch<true, false, false>(p, box, nl, nullptr, nullptr, nullptr, nullptr);
}

std::vector<ContactRecord> PairForces::contacts(const Particles& p, const LeesEdwardsBox& box,
                                                const NeighborList& nl) const {
  std::vector<ContactRecord> out;
  dispatch<false, false, true>(p, box, nl, nullptr, nullptr, nullptr, &out);
  return out;
}

}  // namespace wetgran::engine
