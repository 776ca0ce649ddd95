// The one pair loop: walks the neighbour list, applies HertzRepulsion and CapillaryBridge, updates the
// bridge state (formation on contact, rupture beyond s_c), and accumulates the contact virial
// sum_{i<j} r_ij,a F_ij,b (pressure-like, units.h), energies and counters. Force laws are small
// policies; this loop is the only place that knows about the list layout.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/capillary_bridge.h"
#include "engine/hertz_repulsion.h"
#include "engine/lees_edwards_box.h"
#include "engine/neighbor_list.h"
#include "engine/particles.h"

namespace wetgran::engine {

struct PairSums {
  double wxx = 0, wxy = 0, wyy = 0;  // contact virial (wyx = wxy: central forces)
  double max_overlap = 0;            // largest delta seen
  double elastic = 0, capillary = 0; // energies (only when requested)
  std::int64_t formations = 0, ruptures = 0;
};

struct ContactRecord {
  int i, j;
  double f;  // force of i on j along e_ij: + repulsive, - attractive
};

class PairForces {
 public:
  PairForces(HertzRepulsion repulsion, CapillaryBridge bridge, bool wet)
      : rep_(repulsion), bridge_(bridge), wet_(wet), hertz_(repulsion.alpha == 1.5), linear_(repulsion.alpha == 1.0) {}

  // Forces into p.fx, p.fy (overwritten), bridge state updated. Energies if with_energy.
  PairSums compute(Particles& p, const LeesEdwardsBox& box, NeighborList& nl, bool with_energy) const;
  // Adds the forces of the pairs owned by disks [begin, end) (half list: owner < partner) to p.fx, p.fy
  // without clearing them, updates their bridges and continues the sums in acc. begin and end lie on
  // list blocks (NeighborList::kBlock; end may be the disk count). A sweep over blocks in order gives
  // exactly compute()'s numbers; after the block, the forces on disks < end are complete.
  void add_forces(Particles& p, const LeesEdwardsBox& box, NeighborList& nl, int begin, int end, PairSums& acc) const;
  // Energies and virial only, no state change, no forces (for the ledger at corrected positions).
  PairSums energy_only(const Particles& p, const LeesEdwardsBox& box, const NeighborList& nl) const;
  // Every interacting pair with its force, for drawing.
  std::vector<ContactRecord> contacts(const Particles& p, const LeesEdwardsBox& box, const NeighborList& nl) const;

  const HertzRepulsion& repulsion() const { return rep_; }
  const CapillaryBridge& bridge() const { return bridge_; }
  bool wet() const { return wet_; }

 private:
  struct Acc;
  template <class Pow, bool kWet, bool kEnergy, bool kForces>
  bool interact(double dx, double dy, double contact, const double* ci, const std::uint8_t* sj,
                const std::uint8_t* bflag_k, std::uint8_t* bridged_k, Acc& a, double& f, double& ex, double& ey) const;
  template <class Pow, bool kWet, bool kEnergy, bool kForces, bool kCollect>
  void loop(const Particles& p, const LeesEdwardsBox& box, const NeighborList& nl, double* fx, double* fy,
            std::uint8_t* bridged, std::vector<ContactRecord>* out, int begin, int end, PairSums& s) const;
  template <bool kEnergy, bool kForces, bool kCollect>
  void dispatch_range(const Particles& p, const LeesEdwardsBox& box, const NeighborList& nl, double* fx, double* fy,
                      std::uint8_t* bridged, std::vector<ContactRecord>* out, int begin, int end, PairSums& s) const;
  template <bool kEnergy, bool kForces, bool kCollect>
  PairSums dispatch(const Particles& p, const LeesEdwardsBox& box, const NeighborList& nl, double* fx, double* fy,
                    std::uint8_t* bridged, std::vector<ContactRecord>* out) const;

  HertzRepulsion rep_;
  CapillaryBridge bridge_;
  bool wet_, hertz_, linear_;
};

}  // namespace wetgran::engine
