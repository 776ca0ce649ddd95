// NeighborList: a half Verlet list (each pair once, owner = lower index) in CSR form, built from a
// cell list that is correct under the moving Lees-Edwards offset, with the per-pair bridge flag.
//
// Rebuild criterion in the sheared frame: with u_i the displacement since the last build relative to
// the affine flow (u_y excludes g (x_i0 - L/2), g = shear_rate (t - t0) the strain since the build, or a
// driven box's strain change, LeesEdwardsBox::strain_since), no pair can come from beyond the list
// radius r_l into the interaction radius r_l - skin as long as
//     2 max|u| + |g| r_l < skin,
// since the affine part changes a separation by at most |g| |dx| <= |g| r_l.
// A lab-frame criterion would rebuild every few steps at large L because of the flow itself.
//
// Pair order (the pair loop's speed depends on it): pairs are grouped by blocks of kBlock owners, the
// unit of the blocked sweep (dynamics.h), and within a block the pairs bridged at the build come first.
// Beyond ~20,000 disks the branch predictor can no longer learn, step after step, which pair interacts
// and how many partners each owner has; in this order both come in long runs (a bridge outlives many
// list builds), so the loop is one flat, predictable pass (docs/engine.md, Speed).
#pragma once

#include <cstdint>
#include <vector>

#include "engine/lees_edwards_box.h"
#include "engine/particles.h"
#include "engine/state_stream.h"

namespace wetgran::engine {

class NeighborList {
 public:
  // Disks per block: the pairs of owners [c kBlock, (c + 1) kBlock) are [block_start[c], block_start[c+1]).
  static constexpr int kBlock = 256;

  // extra_range: added to R_i + R_j for the interaction radius (s_c for wet runs); skin: list margin.
  NeighborList(double extra_range, double skin, double max_radius);

  // Builds the list at time t. Bridges present before are carried over (none are lost: a bridged pair is
  // always within range). If `resort`, particles are first re-ordered along the cells, which keeps
  // neighbours close in memory; the permutation is applied to all particle arrays.
  // Every position must be finite and inside the box, [0, L)^2 (as box.wrap leaves it): otherwise nothing
  // changes, bad_disk() names the first disk outside, and build returns false.
  bool build(Particles& p, const LeesEdwardsBox& box, double t, bool resort);
  // The disk the last failed build found outside the box (-1 after a good build).
  int bad_disk() const { return bad_disk_; }
  bool needs_rebuild(const Particles& p, const LeesEdwardsBox& box, double t) const;
  // The two halves of needs_rebuild, for blocked use: the largest |u|^2 of disks [begin, end) (NaN if
  // a position is not finite), and the decision from the largest over all disks.
  double max_displacement2(const Particles& p, const LeesEdwardsBox& box, double t, int begin, int end) const;
  bool rebuild_due(double max_u2, const LeesEdwardsBox& box, double t) const;
  // Keeps the reference positions consistent when a disk crosses the x boundary (shift from box.wrap).
  void on_crossing(int i, int shift, const LeesEdwardsBox& box);

  // Pair k: owner[k] < partner[k], bridged[k] in {0,1}; ordered by block as above.
  std::vector<std::int32_t> owner, partner, block_start;
  std::vector<std::uint8_t> bridged;
  // The pairs' forces of the last evaluation, kPairForceStride doubles per pair (summation_order.h), written
  // by the pair pass (PairForces).
  DiskArray pair_force;
  // Each disk's terms of its force sum in ascending list position: the term 2k (partner of pair k, +e) or
  // 2k + 1 (owner, -e), e = pair_force[2k, 2k + 2). Block by block, the disks are taken in groups of equal
  // term counts, so that the loop over a disk's terms has the same length for a whole group (a loop of
  // varying length would be mispredicted at nearly every disk): group g of block c has
  // term_group_disks[g] disks of term_group_width[g] terms each; groups are numbered across blocks,
  // term_block_groups[c] .. term_block_groups[c + 1]; term_disk lists the disks group after group and
  // incidence their terms, disk after disk, block c's from term_block_start[c].
  std::vector<std::int32_t> incidence, term_disk, term_group_width, term_group_disks, term_block_groups,
      term_block_start;

  std::int64_t builds() const { return builds_; }
  std::int64_t bridge_count() const;
  double skin() const { return skin_; }
  // Bridges that the last build could not find again (must be 0; else the skin was exceeded).
  std::int64_t lost_bridges() const { return lost_bridges_; }

  // Checkpoints: the pairs in their order with their bridge flags, the reference positions and time of the
  // last build, and the build count, so that a continuation rebuilds at the same steps into the same list.
  // The cells and the carried bridges are scratch of build(), filled anew by each build. restore throws
  // CheckpointError when the list does not fit the `disks` disks.
  void save(StateWriter& w) const;
  void restore(StateReader& r, int disks);
  // The strain of a driven box (LeesEdwardsBox::drive) at the last build: saved by the stress protocol's
  // state, not by save(), so that the list's own encoding is that of every protocol.
  double build_strain() const { return strain0_; }
  void set_build_strain(double strain) { strain0_ = strain; }

 private:
  void collect_bridges(int n, const std::vector<int>* new_index_of_old);
  // The incidence lists and the pair forces' room for the pairs as they are, over n disks.
  void index_terms(int n);
  void build_cells(const Particles& p, const LeesEdwardsBox& box);

  double extra_range_, skin_, r_list_max_;
  int nc_ = 0;          // cells per side (0: too few for cells, all pairs are scanned)
  double cell_scale_ = 0;  // nc / L
  std::vector<int> cell_start_, cell_items_, cell_of_;
  DiskArray x0_, y0_;
  double t0_ = 0, offset0_ = 0, strain0_ = 0;
  int disks_ = -1;  // disk count of the last build
  int bad_disk_ = -1;
  std::int64_t builds_ = 0, lost_bridges_ = 0;
  // Bridged pairs carried over a rebuild, CSR by owner.
  std::vector<std::int32_t> carry_start_, carry_partner_;
  // Build scratch: the current block's pairs not bridged (appended after the bridged ones).
  std::vector<std::int32_t> open_owner_, open_partner_;
  std::vector<std::int32_t> near_;  // build scratch: one owner's partners within the list radius
  std::vector<std::int32_t> term_count_, term_first_, width_start_;  // index_terms scratch
};

}  // namespace wetgran::engine
