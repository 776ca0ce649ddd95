// Dynamics: one time step of the equations of motion m r'' = sum_j f_ij, shared by the protocol
// (simulation.cpp) and by the tests' hand-made configurations:
//   predict -> Lees-Edwards offset and wrap -> neighbour-list check/rebuild -> forces -> correct,
// with forces and correction (and optionally the next prediction) in one sweep over blocks of disks.
// With a body field (the cosine protocol, cosine_field.h) the field is evaluated once per step at the
// predicted positions and added to each block's pair forces before its correction; without one the
// step does nothing else.
// It owns no particles and does no measuring; what it learns on the way comes back in StepReport.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "engine/integrator.h"
#include "engine/lees_edwards_box.h"
#include "engine/neighbor_list.h"
#include "engine/pair_forces.h"
#include "engine/particles.h"
#include "engine/state_stream.h"

namespace wetgran::engine {

class CosineField;  // cosine_field.h

struct StepReport {
  PairSums sums;       // of the force evaluation of this step
  bool rebuilt = false;
  std::string failure;  // non-empty: what went wrong (position non-finite or outside the box, lost bridge)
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
  // Advances from (n-1) dt to n dt. With predict_next, each block is also predicted to (n+1) dt right
  // after its correction and hook, while its data are in cache (one pass over the integrator state per
  // step instead of two); the particles then hold predicted, not corrected, positions until the next
  // step, so callers that read the state after this step must pass false. The result is bit-identical.
  StepReport step(Particles& p, std::int64_t n, const BlockHook& after_correct = {}, bool predict_next = false);
  double dt() const { return dt_; }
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
  }

 private:
  LeesEdwardsBox& box_;
  NeighborList& nl_;
  const PairForces& forces_;
  std::unique_ptr<Integrator> integrator_;
  double dt_;
  // Predict, wrap into `box` (its offset at time t), clear the forces, for [begin, end); returns the
  // largest |u|^2 since the list build there (NaN if a position is not finite).
  double predict_block(Particles& p, const LeesEdwardsBox& box, double t, int begin, int end);
  // Steps up to the force sweep: the prediction (unless the last sweep made it) and a list rebuild if due.
  bool prepare(Particles& p, std::int64_t n, StepReport& rep);
  void sweep(Particles& p, std::int64_t n, StepReport& rep, const BlockHook& after_correct, bool predict_next);

  bool resort_ = true;
  CosineField* field_ = nullptr;
  bool predicted_ = false;  // the particles already hold this step's prediction (predict_next)
  std::int64_t predicted_step_ = 0;
  double predicted_u2_ = 0;
};

}  // namespace wetgran::engine
