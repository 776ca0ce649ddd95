// Dynamics: one time step of the equations of motion m r'' = sum_j f_ij, shared by the protocol
// (simulation.cpp) and by the tests' hand-made configurations:
//   predict -> Lees-Edwards offset and wrap -> neighbour-list check/rebuild -> forces -> correct,
// with forces and correction (and optionally the next prediction) in one sweep over blocks of disks.
// With a body field (the cosine protocol, cosine_field.h) the field is evaluated once per step at the
// predicted positions and added to each block's pair forces before its correction; without one the
// step does nothing else.
// It owns no particles and does no measuring; what it learns on the way comes back in StepReport.
//
// Threads (set_threads, docs/engine.md, Threads): with T > 1 the step runs on a BlockTeam of T threads, thread t
// owning the list blocks of block_partition.h, in two phases with the team meeting in between:
//   A: each thread runs the pair pass over its owners (the pairs' forces go into the list), each block's
//      PairSums kept apart;
//   B: each thread, block by block over its own disks, sums each disk's force from its pairs, then adds the
//      field, and runs the correction, the hook and the next prediction (its own largest |u|^2).
// The blocks' sums are merged in block order after the step. The summation order (summation_order.h) does
// not depend on which thread ran a block, so every T gives the one-thread sweep's forces and pair sums, bit
// for bit. The prediction that the sweep did not make runs on the team as well; list builds, the field's
// evaluation and everything outside the step are serial (the calling thread).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/block_partition.h"
#include "engine/block_team.h"
#include "engine/integrator.h"
#include "engine/lees_edwards_box.h"
#include "engine/neighbor_list.h"
#include "engine/packed_disks.h"
#include "engine/pair_forces.h"
#include "engine/particles.h"
#include "engine/state_stream.h"

namespace wetgran::engine {

class CosineField;  // cosine_field.h

struct StepReport {
  PairSums sums;       // of the force evaluation of this step
  bool rebuilt = false;
  std::string failure;  // non-empty: what went wrong (position non-finite or outside the box, lost bridge, an
                        // exception on a thread of the team)
};

class Dynamics {
 public:
  Dynamics(LeesEdwardsBox& box, NeighborList& nl, const PairForces& forces, std::unique_ptr<Integrator> integrator,
           double dt)
      : box_(box), nl_(nl), forces_(forces), integrator_(std::move(integrator)), dt_(dt) {}

  // Builds the list at t = 0, computes the initial forces, initialises the integrator. Fails (report's
  // failure set, nothing computed) when a disk is not inside the box.
  StepReport start(Particles& p);
  // Called for each block of disks right after its correction (e.g. stripe sums while in cache).
  using BlockHook = std::function<void(const Particles&, int begin, int end)>;
  // The same with the thread that runs the block (0 .. threads - 1): with threads, blocks of different threads
  // are measured at the same time, each thread's into sums of its own.
  using ThreadBlockHook = std::function<void(const Particles&, int begin, int end, int thread)>;
  // Advances from (n-1) dt to n dt. With predict_next, each block is also predicted to (n+1) dt right
  // after its correction and hook, while its data are in cache (one pass over the integrator state per
  // step instead of two); the particles then hold predicted, not corrected, positions until the next
  // step, so callers that read the state after this step must pass false. The result is bit-identical.
  // The hook gets the thread of each block (every thread count).
  StepReport step_on_threads(Particles& p, std::int64_t n, const ThreadBlockHook& after_correct,
                             bool predict_next = false);
  // The same with a hook that does not need the thread: with threads, only an empty hook (else throws
  // std::logic_error).
  StepReport step(Particles& p, std::int64_t n, const BlockHook& after_correct = {}, bool predict_next = false);
  double dt() const { return dt_; }
  // Runs the steps from now on on `threads` threads (a new team; 1: none). Throws std::invalid_argument below 1.
  void set_threads(int threads);
  int threads() const { return team_ ? team_->size() : 1; }
  // CPU seconds of the team's other threads since they started (0 with one thread); the calling thread's
  // own are its thread clock's.
  double worker_cpu_seconds() const { return team_ ? team_->worker_cpu_seconds() : 0.0; }
  // Spatial re-sorting permutes disk indices; hand-made test systems that track disks by index turn it off.
  void set_resort(bool on) { resort_ = on; }
  // The body field of the cosine protocol (may be null: none), set before start(). After start() and
  // after each step it holds that force evaluation's forces; it is not owned.
  void set_field(CosineField* field) { field_ = field; }
  // Checkpoints: whether the particles hold the next step's prediction already (and its displacement).
  // The box, list, forces, integrator and field are saved by their owner.
  void save(StateWriter& w) const {
    w.put<std::uint8_t>(predicted_);
    w.put(predicted_step_);
    w.put(predicted_u2_);
  }
  void restore(StateReader& r) {
    predicted_ = r.get<std::uint8_t>() != 0;
    r.get(predicted_step_);
    r.get(predicted_u2_);
    packed_.resize(0);  // packed again from the restored particles at the next step
  }

 private:
  LeesEdwardsBox& box_;
  NeighborList& nl_;
  const PairForces& forces_;
  std::unique_ptr<Integrator> integrator_;
  double dt_;
  // Predict and wrap into `box` (its offset at time t) for [begin, end); returns the
  // largest |u|^2 since the list build there (NaN if a position is not finite).
  double predict_block(Particles& p, const LeesEdwardsBox& box, double t, int begin, int end);
  // Steps up to the force sweep: the prediction (unless the last sweep made it) and a list rebuild if due.
  bool prepare(Particles& p, std::int64_t n, StepReport& rep);
  void sweep(Particles& p, std::int64_t n, StepReport& rep, const ThreadBlockHook& after_correct, bool predict_next);
  // The sweep and the prediction on the team (threads > 1).
  void team_sweep(Particles& p, std::int64_t n, StepReport& rep, const ThreadBlockHook& after_correct,
                  bool predict_next);
  double team_predict(Particles& p, double t);
  // The partition of p's disks among the threads (recomputed when the disk count changes).
  void update_partition(const Particles& p);

  bool resort_ = true;
  CosineField* field_ = nullptr;
  // The pair pass's records of the disks (packed_disks.h): packed where positions change (predict_block),
  // after a list build and when their count does not match the particles' (at the first step, after restore).
  PackedDisks packed_;
  bool predicted_ = false;  // the particles already hold this step's prediction (predict_next)
  std::int64_t predicted_step_ = 0;
  double predicted_u2_ = 0;

  // Threads: the team (null with one thread) and each thread's part.
  struct ThreadPart {
    ThreadBlocks blocks;
    double u2 = 0;  // the largest |u|^2 of its next prediction
  };
  std::unique_ptr<BlockTeam> team_;
  std::vector<ThreadPart> parts_;
  std::vector<PairSums> block_sums_;  // phase A's sums, one per list block
  int partition_disks_ = -1;          // the disk count the partition is of (-1: none)
};

}  // namespace wetgran::engine
