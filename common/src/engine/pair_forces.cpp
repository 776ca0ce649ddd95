#include "engine/pair_forces.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

#include "engine/pair_law.h"
#include "engine/simd_scalar.h"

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

template <class Pow, bool kWet, bool kEnergy, bool kForces, bool kCollect>
void PairForces::loop(const Particles& p, const LeesEdwardsBox& box, const NeighborList& nl, double* pair_force,
                      std::uint8_t* bridged, std::vector<ContactRecord>* out, int begin, int end, PairSums& s) const {
  check_range(p, begin, end);
  const double* x = p.x.data();
  const double* y = p.y.data();
  const double* rad = p.radius.data();
  const std::uint8_t* sp = p.species.data();
  const std::int32_t* owner = nl.owner.data();
  const std::int32_t* partner = nl.partner.data();
  const std::uint8_t* bflag = nl.bridged.data();
  const PairLaw<ScalarIsa, Pow, kWet, kForces> law(rep_.alpha, bridge_.rupture_gap, bridge_.force);
  // The running sums in a local, kept in registers while the loop runs (a store to the list could alias s).
  PairSums a = s;
  // One flat pass over each block's pairs in list order (neighbor_list.h: why this order, and no loop per
  // owner), numbered for the virial lanes as summation_order.h defines.
  for (int c = begin / NeighborList::kBlock, c_end = (end + NeighborList::kBlock - 1) / NeighborList::kBlock;
       c < c_end; ++c) {
    VirialLanes v;
    clear_lanes(v);
    const int kb = nl.block_start[c], ke = nl.block_start[c + 1];
    for (int k0 = kb; k0 < ke; k0 += kChunkPairs) {
      const int k1 = std::min(ke, k0 + kChunkPairs);
      int n = 0;  // interacting pairs of this chunk so far
      for (int k = k0; k < k1; ++k) {
        const int i = owner[k], j = partner[k];
        double dx = x[j] - x[i], dy = y[j] - y[i];
        box.min_image(dx, dy);
        const double r2 = dx * dx + dy * dy, contact = rad[i] + rad[j];
        const bool b = kWet && bflag[k];
        double* t = kForces ? pair_force + static_cast<std::size_t>(kPairForceStride) * k : nullptr;
        if (!law.reaches(r2, contact, b)) {
          if (b) {  // gap beyond s_c: the bridge ruptures and takes eps with it
            if constexpr (kForces) bridged[k] = 0;
            ++a.ruptures;
          }
          if constexpr (kForces) t[0] = t[1] = 0.0;
          continue;
        }
        const double cij = rep_.c[sp[i]][sp[j]];
        const auto e = law.evaluate(dx, dy, r2, contact, cij, b);
        if (e.overlap) {
          a.max_overlap = std::max(a.max_overlap, e.delta);
          if constexpr (kEnergy) a.elastic += rep_.energy(cij, e.delta);
        }
        if constexpr (kWet) {
          if (e.forms) {
            if constexpr (kForces) bridged[k] = 1;
            ++a.formations;
          }
          if constexpr (kEnergy)
            if (e.held) a.capillary += bridge_.energy(-e.delta);
        }
        if constexpr (kForces) {
          t[0] = e.ex;
          t[1] = e.ey;
        }
        const int l = n++ % kSumLanes;
        v.wxx[l] += e.ex * dx;
        v.wxy[l] += e.ex * dy;
        v.wyy[l] += e.ey * dy;
        if constexpr (kCollect) out->push_back({i, j, e.f});
      }
    }
    add_block_virial(a, v);
  }
  s = a;
}

void PairForces::chunked_sweep(const Particles& p, const LeesEdwardsBox& box, NeighborList& nl, int begin, int end,
                               PairSums& s, const PackedDisks* packed) const {
  check_range(p, begin, end);
  const PairSweepInput in{p.x.data(),
                          p.y.data(),
                          p.radius.data(),
                          p.species.data(),
                          packed ? packed->data() : nullptr,
                          nl.owner.data(),
                          nl.partner.data(),
                          nl.block_start.data(),
                          nl.bridged.data(),
                          nl.pair_force.data(),
                          {{rep_.c[0][0], rep_.c[0][1]}, {rep_.c[1][0], rep_.c[1][1]}},
                          box.L(),
                          0.5 * box.L(),
                          box.offset(),
                          bridge_.rupture_gap,
                          bridge_.force,
                          wet_,
                          hertz_};
  sweep_(in, begin / NeighborList::kBlock, (end + NeighborList::kBlock - 1) / NeighborList::kBlock, s);
}

template <bool kEnergy, bool kForces, bool kCollect>
PairSums PairForces::dispatch(const Particles& p, const LeesEdwardsBox& box, const NeighborList& nl, double* pair_force,
                              std::uint8_t* bridged, std::vector<ContactRecord>* out) const {
  PairSums s;
  dispatch_range<kEnergy, kForces, kCollect>(p, box, nl, pair_force, bridged, out, 0, p.size(), s);
  return s;
}

template <bool kEnergy, bool kForces, bool kCollect>
void PairForces::dispatch_range(const Particles& p, const LeesEdwardsBox& box, const NeighborList& nl,
                                double* pair_force, std::uint8_t* bridged, std::vector<ContactRecord>* out, int begin,
                                int end, PairSums& s) const {
  if (hertz_) {
    return wet_ ? loop<HertzPow, true, kEnergy, kForces, kCollect>(p, box, nl, pair_force, bridged, out, begin, end, s)
                : loop<HertzPow, false, kEnergy, kForces, kCollect>(p, box, nl, pair_force, bridged, out, begin, end, s);
  }
  if (linear_) {
    return wet_ ? loop<LinearPow, true, kEnergy, kForces, kCollect>(p, box, nl, pair_force, bridged, out, begin, end, s)
                : loop<LinearPow, false, kEnergy, kForces, kCollect>(p, box, nl, pair_force, bridged, out, begin, end, s);
  }
  return wet_ ? loop<GeneralPow, true, kEnergy, kForces, kCollect>(p, box, nl, pair_force, bridged, out, begin, end, s)
              : loop<GeneralPow, false, kEnergy, kForces, kCollect>(p, box, nl, pair_force, bridged, out, begin, end, s);
}

PairSums PairForces::compute(Particles& p, const LeesEdwardsBox& box, NeighborList& nl, bool with_energy) const {
  PairSums s;
  if (with_energy) {
    s = dispatch<true, true, false>(p, box, nl, nl.pair_force.data(), nl.bridged.data(), nullptr);
  } else {
    pair_pass(p, box, nl, 0, p.size(), s);
  }
  sum_forces(nl, 0, p.size(), p.fx.data(), p.fy.data());
  return s;
}

void PairForces::pair_pass(const Particles& p, const LeesEdwardsBox& box, NeighborList& nl, int begin, int end,
                           PairSums& acc, const PackedDisks* packed) const {
  if (sweep_) return chunked_sweep(p, box, nl, begin, end, acc, packed);
  dispatch_range<false, true, false>(p, box, nl, nl.pair_force.data(), nl.bridged.data(), nullptr, begin, end, acc);
}

namespace {

// The force sums of the disks of one group of `width` terms each, in the order of summation_order.h. A term
// t = 2k + (1 if the disk owns pair k) reads pair k's force at pair_force[kPairForceStride k]; the owner's
// term is -e, exactly (-1) e, its sign from a table, as a branch on it would be mispredicted half the time.
// (x, y) travel together in a two-lane vector (GCC's vector extension: SSE2 on x86-64): each lane is the
// scalar sum, the same bits. kWidth > 0 fixes the width at compile time, so the loop over a disk's terms unrolls
// and the sums of consecutive disks overlap; kWidth = 0 takes it at run time.
using Pair2 = double __attribute__((vector_size(16)));
template <int kWidth>
void sum_group(const double* pf, const std::int32_t*& term, const std::int32_t*& disk, int disks, int width,
               double* fx, double* fy) {
  static constexpr Pair2 kSign[2] = {{1.0, 1.0}, {-1.0, -1.0}};
  const int w = kWidth > 0 ? kWidth : width;
  for (int d = 0; d < disks; ++d, term += w) {
    Pair2 sum = {0.0, 0.0};
    for (int m = 0; m < w; ++m) {
      const std::int32_t t = term[m];
      Pair2 e;
      std::memcpy(&e, pf + kPairForceStride * static_cast<std::size_t>(t >> 1), sizeof e);
      sum += kSign[t & 1] * e;
    }
    const int i = *disk++;
    fx[i] = sum[0];
    fy[i] = sum[1];
  }
}

// Groups up to this width get a loop of their own (a disk of a sheared packing has ~5.5 terms; few have more).
constexpr int kUnrolledWidths = 12;

template <int... kW>
void sum_group_of_width(int width, const double* pf, const std::int32_t*& term, const std::int32_t*& disk, int disks,
                        double* fx, double* fy, std::integer_sequence<int, kW...>) {
  if (!((width == kW + 1 ? (sum_group<kW + 1>(pf, term, disk, disks, width, fx, fy), true) : false) || ...))
    sum_group<0>(pf, term, disk, disks, width, fx, fy);
}

}  // namespace

void PairForces::sum_forces(const NeighborList& nl, int begin, int end, double* fx, double* fy) {
  const double* pf = nl.pair_force.data();
  const int c0 = begin / NeighborList::kBlock, c1 = (end + NeighborList::kBlock - 1) / NeighborList::kBlock;
  const std::int32_t* term = nl.incidence.data() + nl.term_block_start[c0];
  const std::int32_t* disk = nl.term_disk.data() + begin;
  for (int g = nl.term_block_groups[c0], g_end = nl.term_block_groups[c1]; g < g_end; ++g)
    sum_group_of_width(nl.term_group_width[g], pf, term, disk, nl.term_group_disks[g], fx, fy,
                       std::make_integer_sequence<int, kUnrolledWidths>{});
}

void PairForces::block_forces(Particles& p, const LeesEdwardsBox& box, NeighborList& nl, int begin, int end,
                              PairSums& acc, const PackedDisks* packed) const {
  pair_pass(p, box, nl, begin, end, acc, packed);
  sum_forces(nl, begin, end, p.fx.data(), p.fy.data());
}

PairSums PairForces::energy_only(const Particles& p, const LeesEdwardsBox& box, const NeighborList& nl) const {
  return dispatch<true, false, false>(p, box, nl, nullptr, nullptr, nullptr);
}

std::vector<ContactRecord> PairForces::contacts(const Particles& p, const LeesEdwardsBox& box,
                                                const NeighborList& nl) const {
  std::vector<ContactRecord> out;
  dispatch<false, false, true>(p, box, nl, nullptr, nullptr, &out);
  return out;
}

}  // namespace wetgran::engine
