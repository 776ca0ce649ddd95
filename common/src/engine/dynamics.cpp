#include "engine/dynamics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/cosine_field.h"

namespace wetgran::engine {
namespace {
// Disks per block of the fused predict/wrap/check and correct/measure passes (fits L1 comfortably); the
// neighbour list orders its pairs by the same blocks.
constexpr int kBlock = NeighborList::kBlock;
// Combines the largest |u|^2 of blocks, keeping a non-finite value once seen (std::max would drop a NaN).
double max_u2(double a, double b) { return std::isfinite(b) ? std::max(a, b) : b; }
// Why the list could not be built: the disk outside the box. box.wrap brings a disk back from at most one
// box length away, so a finite disk still outside moved more than L in one step.
std::string outside_box(const Particles& p, int i, double L) {
  char buf[200];
  if (std::isfinite(p.x[i]) && std::isfinite(p.y[i])) {
    std::snprintf(buf, sizeof buf,
                  "disk %d at (x %.6g, y %.6g) is outside the box [0, %g)^2 after wrapping: it moved more than the "
                  "box size in one step",
                  i, p.x[i], p.y[i], L);
  } else {
    std::snprintf(buf, sizeof buf, "non-finite position of disk %d (x %g, y %g)", i, p.x[i], p.y[i]);
  }
  return buf;
}
}  // namespace

StepReport Dynamics::start(Particles& p) {
  StepReport rep;
  box_.set_time(0.0);
  if (!nl_.build(p, box_, 0.0, resort_)) {
    rep.failure = outside_box(p, nl_.bad_disk(), box_.L());
    return rep;
  }
  rep.sums = forces_.compute(p, box_, nl_, false);
  if (field_) {
    field_->evaluate(p, 0.0);
    field_->add_to(p, 0, p.size());
  }
  integrator_->init(p, dt_);
  return rep;
}

double Dynamics::predict_block(Particles& p, const LeesEdwardsBox& box, double t, int begin, int end) {
  integrator_->predict(p, dt_, begin, end);
  for (int i = begin; i < end; ++i) {
    const int shift = box.wrap(p.x[i], p.y[i], p.vy[i]);
    if (shift) nl_.on_crossing(i, shift, box);
  }
  // The predictor was the last to read this step's forces: clear them for the next force sweep.
  std::fill(p.fx.begin() + begin, p.fx.begin() + end, 0.0);
  std::fill(p.fy.begin() + begin, p.fy.begin() + end, 0.0);
  return nl_.max_displacement2(p, box, t, begin, end);
}

bool Dynamics::prepare(Particles& p, std::int64_t n, StepReport& rep) {
  const double t = n * dt_;
  const int np = p.size();
  double u2 = 0.0;
  if (predicted_) {
    predicted_ = false;
    if (n != predicted_step_) {  // the prediction was made for another step
      rep.failure = "step " + std::to_string(n) + " follows a prediction for step " + std::to_string(predicted_step_);
      return false;
    }
    u2 = predicted_u2_;
  } else {
    box_.set_time(t);
    for (int b = 0; b < np; b += kBlock) u2 = max_u2(u2, predict_block(p, box_, t, b, std::min(np, b + kBlock)));
  }
  if (!std::isfinite(u2)) {
    rep.failure = "non-finite disk position";
    return false;
  }
  if (nl_.rebuild_due(u2, box_, t)) {
    // Re-sorting at every build keeps partners close in memory; it costs about one step's worth of
    // copying per build, every few hundred steps.
    if (!nl_.build(p, box_, t, resort_)) {
      rep.failure = outside_box(p, nl_.bad_disk(), box_.L());
      return false;
    }
    rep.rebuilt = true;
    if (nl_.lost_bridges() != 0) {
      rep.failure = "disk displacement beyond the neighbour-list skin: a bridged pair left the list (dt too large?)";
      return false;
    }
  }
  return true;
}

StepReport Dynamics::step(Particles& p, std::int64_t n, const BlockHook& after_correct, bool predict_next) {
  StepReport rep;
  if (prepare(p, n, rep)) sweep(p, n, rep, after_correct, predict_next);
  return rep;
}

void Dynamics::sweep(Particles& p, std::int64_t n, StepReport& rep, const BlockHook& after_correct,
                     bool predict_next) {
  const int np = p.size();
  // One sweep in blocks: the pairs owned by a block (half list, owner < partner), after which every
  // force on the block's disks is complete (pairs with lower owners came earlier), so the block is
  // corrected, measured and -- with predict_next -- predicted while in cache. Later blocks read only
  // disks of higher index, which are still at this step's prediction.
  const double t_next = (n + 1) * dt_;
  LeesEdwardsBox next_box = box_;  // the offset the next prediction wraps with
  if (predict_next) next_box.set_time(t_next);
  double next_u2 = 0.0;
  // Every disk holds this step's prediction (after any re-sort): the field's mean is known before the sweep.
  if (field_) field_->evaluate(p, n * dt_);
  for (int b = 0; b < np; b += kBlock) {
    const int e = std::min(np, b + kBlock);
    forces_.add_forces(p, box_, nl_, b, e, rep.sums);
    if (field_) field_->add_to(p, b, e);
    integrator_->correct(p, dt_, b, e);
    if (after_correct) after_correct(p, b, e);
    if (predict_next) next_u2 = max_u2(next_u2, predict_block(p, next_box, t_next, b, e));
  }
  if (predict_next) {
    box_ = next_box;
    predicted_ = true;
    predicted_step_ = n + 1;
    predicted_u2_ = next_u2;
  }
}

}  // namespace wetgran::engine
