#include "engine/dynamics.h"

#include <algorithm>
#include <cmath>

namespace wetgran::engine {
namespace {
// Re-sort disks along the cell list every this many neighbour-list builds (memory locality).
constexpr int kResortEvery = 10;
// Disks per block of the fused predict/wrap/check and correct/measure passes (fits L1 comfortably).
constexpr int kBlock = 256;
}  // namespace

PairSums Dynamics::start(Particles& p) {
  box_.set_time(0.0);
  nl_.build(p, box_, 0.0, resort_);
  const PairSums s = forces_.compute(p, box_, nl_, false);
  integrator_->init(p, dt_);
  return s;
}

StepReport Dynamics::step(Particles& p, std::int64_t n, const BlockHook& after_correct) {
  StepReport rep;
  const double t = n * dt_;
  const int np = p.size();
  box_.set_time(t);
  double max_u2 = 0.0;
  for (int b = 0; b < np; b += kBlock) {
    const int e = std::min(np, b + kBlock);
    integrator_->predict(p, dt_, b, e);
    for (int i = b; i < e; ++i) {
      const int shift = box_.wrap(p.x[i], p.y[i], p.vy[i]);
      if (shift) nl_.on_crossing(i, shift, box_);
    }
    const double u2 = nl_.max_displacement2(p, box_, t, b, e);
    max_u2 = std::isfinite(u2) ? std::max(max_u2, u2) : u2;
  }
  if (!std::isfinite(max_u2)) {
    rep.failure = "non-finite disk position";
    return rep;
  }
  if (nl_.rebuild_due(max_u2, box_, t)) {
    nl_.build(p, box_, t, resort_ && (++builds_ % kResortEvery) == 0);
    rep.rebuilt = true;
    if (nl_.lost_bridges() != 0) {
      rep.failure = "disk displacement beyond the neighbour-list skin: a bridged pair left the list (dt too large?)";
      return rep;
    }
  }
  rep.sums = forces_.compute(p, box_, nl_, false);
  for (int b = 0; b < np; b += kBlock) {
    const int e = std::min(np, b + kBlock);
    integrator_->correct(p, dt_, b, e);
    if (after_correct) after_correct(p, b, e);
  }
  return rep;
}

}  // namespace wetgran::engine
