// The one pair loop: walks the neighbour list, applies the pair law (pair_law.h: HertzRepulsion and
// CapillaryBridge), updates the bridge state (formation on contact, rupture beyond s_c), and accumulates the
// contact virial sum_{i<j} r_ij,a F_ij,b (pressure-like, units.h), energies and counters (PairSums,
// pair_sums.h). A force evaluation is two passes:
// the pair pass stores each pair's force in the list (NeighborList::pair_force), then each disk's force is
// the sum of its pairs' forces, in the order of summation_order.h. The pair pass runs on one of the kernels
// of pair_kernel.h, all bit-identical; energies and contact lists always run the scalar loop.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/capillary_bridge.h"
#include "engine/hertz_repulsion.h"
#include "engine/lees_edwards_box.h"
#include "engine/neighbor_list.h"
#include "engine/packed_disks.h"
#include "engine/pair_chunk.h"
#include "engine/pair_kernel.h"
#include "engine/pair_sums.h"
#include "engine/particles.h"

namespace wetgran::engine {

struct ContactRecord {
  int i, j;
  double f;  // force of i on j along e_ij: + repulsive, - attractive
};

class PairForces {
 public:
  PairForces(HertzRepulsion repulsion, CapillaryBridge bridge, bool wet, PairKernel kernel = default_pair_kernel());

  // Forces into p.fx, p.fy (set), bridge state updated. Energies if with_energy.
  PairSums compute(Particles& p, const LeesEdwardsBox& box, NeighborList& nl, bool with_energy) const;
  // The pair pass for the pairs owned by disks [begin, end) (half list: owner < partner): their forces into
  // nl.pair_force, their bridges updated, their sums added to acc block after block (summation_order.h).
  // begin and end lie on list blocks (NeighborList::kBlock; end may be the disk count). Passes over
  // disjoint ranges may run at the same time on different threads. `packed`, if given, holds the records of
  // every disk as p holds them now (packed_disks.h); the vector kernels then read those.
  void pair_pass(const Particles& p, const LeesEdwardsBox& box, NeighborList& nl, int begin, int end,
                 PairSums& acc, const PackedDisks* packed = nullptr) const;
  // Sets fx[i], fy[i] of disks [begin, end) to the sum of their pairs' forces (summation_order.h): the pair
  // pass must have run, in this evaluation, over every pair of these disks.
  static void sum_forces(const NeighborList& nl, int begin, int end, double* fx, double* fy);
  // The pair pass over [begin, end), then sum_forces for the same disks into p.fx, p.fy: in a sweep over the
  // blocks in order, the pairs of lower owners have been through the pass before, so the forces on the
  // block's disks are complete, and the sweep gives exactly compute()'s numbers.
  void block_forces(Particles& p, const LeesEdwardsBox& box, NeighborList& nl, int begin, int end,
                    PairSums& acc, const PackedDisks* packed = nullptr) const;
  // Energies and virial only, no state change, no forces (for the ledger at corrected positions).
  PairSums energy_only(const Particles& p, const LeesEdwardsBox& box, const NeighborList& nl) const;
  // Every interacting pair with its force, for drawing.
  std::vector<ContactRecord> contacts(const Particles& p, const LeesEdwardsBox& box, const NeighborList& nl) const;

  const HertzRepulsion& repulsion() const { return rep_; }
  const CapillaryBridge& bridge() const { return bridge_; }
  bool wet() const { return wet_; }
  // Chooses the force sweep's kernel; throws std::invalid_argument when this CPU cannot run it.
  void set_kernel(PairKernel kernel);
  // The kernel the force sweep runs: the one chosen, or the scalar loop for a law other than Hertz and linear
  // (alpha neither 3/2 nor 1), which only the scalar loop has.
  PairKernel kernel() const { return sweep_ ? kernel_ : PairKernel::Scalar; }

 private:
  template <class Pow, bool kWet, bool kEnergy, bool kForces, bool kCollect>
  void loop(const Particles& p, const LeesEdwardsBox& box, const NeighborList& nl, double* pair_force,
            std::uint8_t* bridged, std::vector<ContactRecord>* out, int begin, int end, PairSums& s) const;
  // The pair pass on a vector kernel (pair_chunk.h).
  void chunked_sweep(const Particles& p, const LeesEdwardsBox& box, NeighborList& nl, int begin, int end,
                     PairSums& s, const PackedDisks* packed) const;
  template <bool kEnergy, bool kForces, bool kCollect>
  void dispatch_range(const Particles& p, const LeesEdwardsBox& box, const NeighborList& nl, double* pair_force,
                      std::uint8_t* bridged, std::vector<ContactRecord>* out, int begin, int end, PairSums& s) const;
  template <bool kEnergy, bool kForces, bool kCollect>
  PairSums dispatch(const Particles& p, const LeesEdwardsBox& box, const NeighborList& nl, double* pair_force,
                    std::uint8_t* bridged, std::vector<ContactRecord>* out) const;

  HertzRepulsion rep_;
  CapillaryBridge bridge_;
  bool wet_, hertz_, linear_;
  PairKernel kernel_ = PairKernel::Scalar;
  // The vector kernel of kernel_ for this law, or null: the scalar loop.
  void (*sweep_)(const PairSweepInput&, int, int, PairSums&) = nullptr;
};

}  // namespace wetgran::engine
