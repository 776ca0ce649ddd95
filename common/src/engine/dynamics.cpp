#include "engine/dynamics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <stdexcept>

#include "engine/cosine_field.h"
#include "engine/target_clones.h"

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
// Whether any disk of [begin, end) lies outside [0, L)^2, where LeesEdwardsBox::wrap would move it (a NaN
// position is not: wrap leaves it). One pass without branches (compiled per instruction set): the wrap loop,
// with its branches, runs only for the few blocks that have a disk to wrap.
WETGRAN_CLONES bool any_outside(const double* __restrict x, const double* __restrict y, int begin, int end, double L) {
  int out = 0;
  for (int i = begin; i < end; ++i) out |= (x[i] >= L) | (x[i] < 0.0) | (y[i] >= L) | (y[i] < 0.0);
  return out != 0;
}
// Asks the caches for the block's integrator state (velocities and the integrator's arrays), which the
// correction after the block's pair pass touches first: the pair pass takes long enough for it to arrive.
void prefetch_block(const Particles& p, int begin, int end) {
  constexpr int kLine = 64 / sizeof(double);
  const auto ahead = [&](const DiskArray& a) {
    for (int i = begin; i < end; i += kLine) __builtin_prefetch(a.data() + i, 1, 3);
  };
  ahead(p.vx);
  ahead(p.vy);
  for (const DiskArray& a : p.extra) ahead(a);
}
}  // namespace

void Dynamics::set_threads(int threads) {
  if (threads < 1) throw std::invalid_argument("Dynamics: threads " + std::to_string(threads) + " must be >= 1");
  team_ = threads > 1 ? std::make_unique<BlockTeam>(threads) : nullptr;
  parts_.assign(threads > 1 ? threads : 0, ThreadPart{});
  partition_disks_ = -1;
}

void Dynamics::update_partition(const Particles& p) {
  const int np = p.size();
  if (partition_disks_ == np) return;
  const std::vector<ThreadBlocks> part = partition_blocks(np, team_->size());
  for (std::size_t t = 0; t < parts_.size(); ++t) parts_[t].blocks = part[t];
  block_sums_.assign((np + kBlock - 1) / kBlock, PairSums{});
  partition_disks_ = np;
}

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
  if (any_outside(p.x.data(), p.y.data(), begin, end, box.L())) {
    for (int i = begin; i < end; ++i) {
      const int shift = box.wrap(p.x[i], p.y[i], p.vy[i]);
      if (shift) nl_.on_crossing(i, shift, box);
    }
  }
  packed_.pack_positions(p, begin, end);
  return nl_.max_displacement2(p, box, t, begin, end);
}

bool Dynamics::prepare(Particles& p, std::int64_t n, StepReport& rep) {
  const double t = n * dt_;
  const int np = p.size();
  double u2 = 0.0;
  const bool unpacked = packed_.disks() != np;  // no records of these disks yet
  if (unpacked) packed_.resize(np);
  if (predicted_) {
    predicted_ = false;
    if (n != predicted_step_) {  // the prediction was made for another step
      rep.failure = "step " + std::to_string(n) + " follows a prediction for step " + std::to_string(predicted_step_);
      return false;
    }
    u2 = predicted_u2_;
  } else if (team_) {
    box_.set_time(t);
    u2 = team_predict(p, t);
  } else {
    box_.set_time(t);
    for (int b = 0; b < np; b += kBlock) u2 = max_u2(u2, predict_block(p, box_, t, b, std::min(np, b + kBlock)));
  }
  if (unpacked) packed_.pack(p, 0, np);  // the first step, or the first after a restore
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
    packed_.pack(p, 0, np);  // the build re-sorted the disks
    rep.rebuilt = true;
    if (nl_.lost_bridges() != 0) {
      rep.failure = "disk displacement beyond the neighbour-list skin: a bridged pair left the list (dt too large?)";
      return false;
    }
  }
  return true;
}

StepReport Dynamics::step_on_threads(Particles& p, std::int64_t n, const ThreadBlockHook& after_correct,
                                     bool predict_next) {
  StepReport rep;
  if (!team_) {
    if (prepare(p, n, rep)) sweep(p, n, rep, after_correct, predict_next);
    return rep;
  }
  // What a thread of the team throws ends the step as its failure (the team rethrows it here).
  try {
    if (prepare(p, n, rep)) team_sweep(p, n, rep, after_correct, predict_next);
  } catch (const std::exception& e) {
    rep.failure = std::string("a thread of the step failed: ") + e.what();
  } catch (...) {
    rep.failure = "a thread of the step failed (unknown exception)";
  }
  return rep;
}

StepReport Dynamics::step(Particles& p, std::int64_t n, const BlockHook& after_correct, bool predict_next) {
  if (after_correct && team_)
    throw std::logic_error("Dynamics::step: a BlockHook is for one thread; with threads, pass a ThreadBlockHook");
  ThreadBlockHook hook;
  if (after_correct) hook = [&after_correct](const Particles& q, int b, int e, int) { after_correct(q, b, e); };
  return step_on_threads(p, n, hook, predict_next);
}

void Dynamics::sweep(Particles& p, std::int64_t n, StepReport& rep, const ThreadBlockHook& after_correct,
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
    prefetch_block(p, b, e);
    forces_.block_forces(p, box_, nl_, b, e, rep.sums, &packed_);
    if (field_) field_->add_to(p, b, e);
    integrator_->correct(p, dt_, b, e);
    if (after_correct) after_correct(p, b, e, 0);
    if (predict_next) next_u2 = max_u2(next_u2, predict_block(p, next_box, t_next, b, e));
  }
  if (predict_next) {
    box_ = next_box;
    predicted_ = true;
    predicted_step_ = n + 1;
    predicted_u2_ = next_u2;
  }
}

double Dynamics::team_predict(Particles& p, double t) {
  update_partition(p);
  team_->run(1, [&](int thread, int) {
    ThreadPart& w = parts_[thread];
    w.u2 = 0.0;
    for (int b = w.blocks.begin; b < w.blocks.end; b += kBlock)
      w.u2 = max_u2(w.u2, predict_block(p, box_, t, b, std::min(w.blocks.end, b + kBlock)));
  });
  double u2 = 0.0;
  for (const ThreadPart& w : parts_) u2 = max_u2(u2, w.u2);
  return u2;
}

void Dynamics::team_sweep(Particles& p, std::int64_t n, StepReport& rep, const ThreadBlockHook& after_correct,
                          bool predict_next) {
  update_partition(p);
  const double t_next = (n + 1) * dt_;
  LeesEdwardsBox next_box = box_;
  if (predict_next) next_box.set_time(t_next);
  if (field_) field_->evaluate(p, n * dt_);
  team_->run(2, [&](int thread, int phase) {
    ThreadPart& w = parts_[thread];
    const int begin = w.blocks.begin, end = w.blocks.end;
    if (phase == 0) {  // A: the pair pass over this thread's owners, each block's sums kept apart
      for (int b = begin; b < end; b += kBlock) {
        PairSums& s = block_sums_[b / kBlock];
        s = PairSums{};
        forces_.pair_pass(p, box_, nl_, b, std::min(end, b + kBlock), s, &packed_);
      }
      return;
    }
    // B: block by block over this thread's disks, every pair's force is known: as the one-thread sweep.
    w.u2 = 0.0;
    for (int b = begin; b < end; b += kBlock) {
      const int e = std::min(end, b + kBlock);
      PairForces::sum_forces(nl_, b, e, p.fx.data(), p.fy.data());
      if (field_) field_->add_to(p, b, e);
      integrator_->correct(p, dt_, b, e);
      if (after_correct) after_correct(p, b, e, thread);
      if (predict_next) w.u2 = max_u2(w.u2, predict_block(p, next_box, t_next, b, e));
    }
  });
  // Merged in block order, as the one-thread sweep adds them: the same bits for every thread count.
  PairSums& s = rep.sums;
  for (const PairSums& b : block_sums_) add_sums(s, b);
  if (predict_next) {
    double next_u2 = 0.0;
    for (const ThreadPart& w : parts_) next_u2 = max_u2(next_u2, w.u2);
    box_ = next_box;
    predicted_ = true;
    predicted_step_ = n + 1;
    predicted_u2_ = next_u2;
  }
}

}  // namespace wetgran::engine
