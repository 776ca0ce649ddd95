// Dynamics: one time step of the equations of motion m r'' = sum_j f_ij, shared by the protocol
// (simulation.cpp) and by the tests' hand-made configurations:
//   predict -> Lees-Edwards offset and wrap -> neighbour-list check/rebuild -> forces -> correct,
// with forces and correction (and optionally the next prediction) in one sweep over blocks of disks,
// and, when enabled (set_two_steps; off in runs), two steps per sweep for large systems (step_two).
// It owns no particles and does no measuring; what it learns on the way comes back in StepReport.
//
// Two steps per sweep (temporal blocking): beyond a few thousand disks the state no longer fits in
// L2 and each step streams it from L3 (~290 B per disk). Disks are sorted along the cell list, so the
// partners of a block's disks lie at most `lag` blocks further on -- except the pairs of the first
// blocks (the head: the first cell column), which reach across the periodic boundary to the last
// blocks. The sweep therefore runs step n+1 `lag` blocks behind step n over the blocks after the head
// and does the head's step n+1 last; the head's pairs with a partner beyond it (the "cut") are
// evaluated when their partner block is reached, their force on the head kept until then. The
// neighbour list must hold over both steps: the second is only taken when the list provably (with a
// factor 2 on the fastest disk's speed) stays valid, and that is checked exactly once the first step
// is done.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/integrator.h"
#include "engine/lees_edwards_box.h"
#include "engine/neighbor_list.h"
#include "engine/pair_forces.h"
#include "engine/particles.h"

namespace wetgran::engine {

struct StepReport {
  PairSums sums;       // of the force evaluation of this step
  bool rebuilt = false;
  std::string failure;  // non-empty: what went wrong (non-finite position, lost bridge)
};

class Dynamics {
 public:
  Dynamics(LeesEdwardsBox& box, NeighborList& nl, const PairForces& forces, std::unique_ptr<Integrator> integrator,
           double dt)
      : box_(box), nl_(nl), forces_(forces), integrator_(std::move(integrator)), dt_(dt) {}

  // Builds the list at t = 0, computes the initial forces, initialises the integrator.
  PairSums start(Particles& p);
  // Called for each block of disks right after its correction (e.g. stripe sums while in cache).
  using BlockHook = std::function<void(const Particles&, int begin, int end)>;
  // Advances from (n-1) dt to n dt. With predict_next, each block is also predicted to (n+1) dt right
  // after its correction and hook, while its data are in cache (one pass over the integrator state per
  // step instead of two); the particles then hold predicted, not corrected, positions until the next
  // step, so callers that read the state after this step must pass false. The result is bit-identical.
  StepReport step(Particles& p, std::int64_t n, const BlockHook& after_correct = {}, bool predict_next = false);
  // Steps n and, if two steps are enabled, the system is large enough and the list stays valid, n + 1
  // in one sweep; returns the
  // number of steps done (1 or 2) with their reports in rep[0], rep[1], the hooks called for each step's
  // blocks. The state after step n is never available (as with step's predict_next); predict_next says
  // whether the last step done also predicts the next. Same trajectory as single steps, up to the order
  // of the force sums on the disks of the cut (last bits).
  int step_two(Particles& p, std::int64_t n, StepReport rep[2], const BlockHook& hook_n, const BlockHook& hook_n1,
               bool predict_next);
  double dt() const { return dt_; }
  // Spatial re-sorting permutes disk indices; hand-made test systems that track disks by index turn it off.
  void set_resort(bool on) { resort_ = on; }
  // Allows step_two to take two steps per sweep (else it always takes one). Off in runs for now: at
  // L = 70 (64 seeds, docs/engine.md) nu came out 0.3 % lower with it, at 1.8 standard errors; until
  // that is settled, only the tests use it.
  void set_two_steps(bool on) { two_steps_ = on; }

 private:
  LeesEdwardsBox& box_;
  NeighborList& nl_;
  const PairForces& forces_;
  std::unique_ptr<Integrator> integrator_;
  double dt_;
  // The largest |u|^2 since the list build (NaN once a position is not finite) and the largest |c|^2
  // of the peculiar velocity c = v - ideal profile (measured only with_speed: when a two-step plan
  // exists), over the disks predicted so far.
  struct Motion {
    double u2 = 0, c2 = 0;
    bool with_speed = true;
    void add(const Motion& m);
  };
  // Predict, wrap into `box` (its offset at time t), clear the forces, and the motion, for [begin, end).
  Motion predict_block(Particles& p, const LeesEdwardsBox& box, double t, int begin, int end);
  // Steps up to the force sweep: the prediction (unless the last sweep made it) and a list rebuild if due.
  bool prepare(Particles& p, std::int64_t n, StepReport& rep, Motion& motion);
  void sweep_one(Particles& p, std::int64_t n, StepReport& rep, const BlockHook& after_correct, bool predict_next);
  // The lag and the cut of the two-step sweep for the current list (after each build).
  void plan_two_steps(const Particles& p);
  void finish_second(Particles& p, int block, StepReport& rep, const LeesEdwardsBox& box, const BlockHook& hook,
                     const LeesEdwardsBox* next_box, double t_next, Motion& next);

  std::int64_t builds_ = 0;
  bool resort_ = true;
  bool two_steps_ = false;
  bool predicted_ = false;  // the particles already hold this step's prediction (predict_next)
  std::int64_t predicted_step_ = 0;
  Motion predicted_motion_;
  // Two-step plan, valid for list build number planned_build_.
  std::int64_t planned_build_ = -1;
  int lag_ = -1;                          // < 0: two steps per sweep not worth it or not possible
  int head_ = 1;                         // blocks [0, head_) are the head, done last
  std::vector<ListedPair> cut_, inner_;   // the head's pairs with a partner beyond / inside the head
  std::vector<int> cut_start_;            // cut_ by partner block: [cut_start_[c], cut_start_[c+1])
  std::vector<double> cut_fx_, cut_fy_;   // the cut pairs' force on their owner in the head
};

}  // namespace wetgran::engine
