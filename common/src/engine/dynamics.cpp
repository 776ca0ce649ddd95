#include "engine/dynamics.h"

#include <cmath>

namespace wetgran::engine {
namespace {
// Re-sort disks along the cell list every this many neighbour-list builds (memory locality).
constexpr int kResortEvery = 10;
}  // namespace

PairSums Dynamics::start(Particles& p) {
  box_.set_time(0.0);
  nl_.build(p, box_, 0.0, resort_);
  const PairSums s = forces_.compute(p, box_, nl_, false);
  integrator_->init(p, dt_);
  return s;
}

StepReport Dynamics::step(Particles& p, std::int64_t n) {
  StepReport rep;
  const double t = n * dt_;
  integrator_->predict(p, dt_);
  box_.set_time(t);
  const int np = p.size();
  for (int i = 0; i < np; ++i) {
    const int shift = box_.wrap(p.x[i], p.y[i], p.vy[i]);
    if (shift) nl_.on_crossing(i, shift, box_);
  }
  const bool rebuild = nl_.needs_rebuild(p, box_, t);
  if (!std::isfinite(nl_.last_max_displacement2())) {
    rep.failure = "non-finite disk position";
    return rep;
  }
  if (rebuild) {
    nl_.build(p, box_, t, resort_ && (++builds_ % kResortEvery) == 0);
    rep.rebuilt = true;
    if (nl_.lost_bridges() != 0) {
      rep.failure = "disk displacement beyond the neighbour-list skin: a bridged pair left the list (dt too large?)";
      return rep;
    }
  }
  rep.sums = forces_.compute(p, box_, nl_, false);
  integrator_->correct(p, dt_);
  return rep;
}

}  // namespace wetgran::engine
