#include "engine/dynamics.h"

#include <algorithm>
#include <cmath>

namespace wetgran::engine {
namespace {
// Re-sort disks along the cell list at every neighbour-list build (memory locality; it costs about one
// step's worth of copying per build). Between builds a disk that crosses x = L keeps its index, and
// only a build can give it partners at the other end of the order; re-sorting at each build keeps
// every pair's partner within a few blocks of its owner, which the two-step sweep needs.
constexpr int kResortEvery = 1;
// Disks per block of the fused predict/wrap/check and correct/measure passes (fits L1 comfortably); the
// neighbour list orders its pairs by the same blocks.
constexpr int kBlock = NeighborList::kBlock;
// Below this many disks (~0.6 MB of state) a step runs from L2 and two steps per sweep do not pay.
constexpr int kTwoStepMinDisks = 4096;
}  // namespace

PairSums Dynamics::start(Particles& p) {
  box_.set_time(0.0);
  nl_.build(p, box_, 0.0, resort_);
  const PairSums s = forces_.compute(p, box_, nl_, false);
  integrator_->init(p, dt_);
  return s;
}

void Dynamics::Motion::add(const Motion& m) {
  // Keep a non-finite displacement once seen (std::max would drop a NaN).
  u2 = std::isfinite(m.u2) ? std::max(u2, m.u2) : m.u2;
  c2 = std::max(c2, m.c2);
  with_speed = with_speed && m.with_speed;
}

Dynamics::Motion Dynamics::predict_block(Particles& p, const LeesEdwardsBox& box, double t, int begin, int end) {
  integrator_->predict(p, dt_, begin, end);
  for (int i = begin; i < end; ++i) {
    const int shift = box.wrap(p.x[i], p.y[i], p.vy[i]);
    if (shift) nl_.on_crossing(i, shift, box);
  }
  double c2 = 0.0;
  if (lag_ >= 0) {  // only step_two reads the speed
    for (int i = begin; i < end; ++i) {
      const double cy = p.vy[i] - box.ideal_vy(p.x[i]);
      c2 = std::max(c2, p.vx[i] * p.vx[i] + cy * cy);
    }
  }
  // The predictor was the last to read this step's forces: clear them for the next force sweep.
  std::fill(p.fx.begin() + begin, p.fx.begin() + end, 0.0);
  std::fill(p.fy.begin() + begin, p.fy.begin() + end, 0.0);
  return {nl_.max_displacement2(p, box, t, begin, end), c2, lag_ >= 0};
}

bool Dynamics::prepare(Particles& p, std::int64_t n, StepReport& rep, Motion& motion) {
  const double t = n * dt_;
  const int np = p.size();
  motion = {};
  if (predicted_) {
    predicted_ = false;
    if (n != predicted_step_) {  // the prediction was made for another step
      rep.failure = "step " + std::to_string(n) + " follows a prediction for step " + std::to_string(predicted_step_);
      return false;
    }
    motion = predicted_motion_;
  } else {
    box_.set_time(t);
    for (int b = 0; b < np; b += kBlock) motion.add(predict_block(p, box_, t, b, std::min(np, b + kBlock)));
  }
  if (!std::isfinite(motion.u2)) {
    rep.failure = "non-finite disk position";
    return false;
  }
  if (nl_.rebuild_due(motion.u2, box_, t)) {
    nl_.build(p, box_, t, resort_ && (++builds_ % kResortEvery) == 0);
    rep.rebuilt = true;
    motion.u2 = 0.0;  // displacements now count from here
    if (nl_.lost_bridges() != 0) {
      rep.failure = "disk displacement beyond the neighbour-list skin: a bridged pair left the list (dt too large?)";
      return false;
    }
  }
  return true;
}

StepReport Dynamics::step(Particles& p, std::int64_t n, const BlockHook& after_correct, bool predict_next) {
  StepReport rep;
  Motion motion;
  if (prepare(p, n, rep, motion)) sweep_one(p, n, rep, after_correct, predict_next);
  return rep;
}

void Dynamics::sweep_one(Particles& p, std::int64_t n, StepReport& rep, const BlockHook& after_correct,
                         bool predict_next) {
  const int np = p.size();
  // One sweep in blocks: the pairs owned by a block (half list, owner < partner), after which every
  // force on the block's disks is complete (pairs with lower owners came earlier), so the block is
  // corrected, measured and -- with predict_next -- predicted while in cache. Later blocks read only
  // disks of higher index, which are still at this step's prediction.
  const double t_next = (n + 1) * dt_;
  LeesEdwardsBox next_box = box_;  // the offset the next prediction wraps with
  if (predict_next) next_box.set_time(t_next);
  Motion next;
  for (int b = 0; b < np; b += kBlock) {
    const int e = std::min(np, b + kBlock);
    forces_.add_forces(p, box_, nl_, b, e, rep.sums);
    integrator_->correct(p, dt_, b, e);
    if (after_correct) after_correct(p, b, e);
    if (predict_next) next.add(predict_block(p, next_box, t_next, b, e));
  }
  if (predict_next) {
    box_ = next_box;
    predicted_ = true;
    predicted_step_ = n + 1;
    predicted_motion_ = next;
  }
}

void Dynamics::plan_two_steps(const Particles& p) {
  planned_build_ = nl_.builds();
  const int np = p.size(), nb = (np + kBlock - 1) / kBlock;
  lag_ = -1;
  if (!two_steps_ || np < kTwoStepMinDisks) return;
  // reach[b]: how many blocks past its own the farthest partner of block b's disks lies.
  std::vector<int> reach(nb, 0);
  for (std::size_t k = 0; k < nl_.partner.size(); ++k) {
    const int b = nl_.owner[k] / kBlock;
    reach[b] = std::max(reach[b], nl_.partner[k] / kBlock - b);
  }
  // The head [0, head) holds the blocks whose pairs reach across the periodic boundary (the first
  // cell column, longer than a block); the lag is the farthest reach of the rest. Choose the split that
  // keeps both small: the head is done last, out of cache, and the lag is the in-cache window.
  std::vector<int> reach_after(nb + 1, 0);
  for (int b = nb - 1; b >= 0; --b) reach_after[b] = std::max(reach[b], reach_after[b + 1]);
  int head = 1;
  for (int h = 2; h <= nb / 8; ++h)
    if (h + reach_after[h] < head + reach_after[head]) head = h;
  const int lag = reach_after[head];
  // Worth it only if most of the sweep runs both steps at once.
  if (nb < 4 * (head + lag)) return;
  lag_ = lag;
  head_ = head;
  const int head_end = std::min(np, head * kBlock);
  inner_.clear();
  std::vector<ListedPair> cut;
  cut_start_.assign(nb + 1, 0);
  for (int k = 0, k_end = nl_.pairs_end(head_end); k < k_end; ++k) {
    const ListedPair pr{nl_.owner[k], k};
    if (nl_.partner[k] < head_end) {
      inner_.push_back(pr);
    } else {
      cut.push_back(pr);
      ++cut_start_[nl_.partner[k] / kBlock + 1];
    }
  }
  for (int c = 0; c < nb; ++c) cut_start_[c + 1] += cut_start_[c];
  cut_.resize(cut.size());
  std::vector<int> fill(cut_start_.begin(), cut_start_.end() - 1);
  for (const auto& pr : cut) cut_[fill[nl_.partner[pr.k] / kBlock]++] = pr;
  cut_fx_.assign(cut_.size(), 0.0);
  cut_fy_.assign(cut_.size(), 0.0);
}

void Dynamics::finish_second(Particles& p, int block, StepReport& rep, const LeesEdwardsBox& box,
                             const BlockHook& hook, const LeesEdwardsBox* next_box, double t_next, Motion& next) {
  const int np = p.size();
  int b = block * kBlock, e = std::min(np, b + kBlock);
  if (block >= head_) {
    // The cut pairs ending in this block first: both disks are at this step's prediction now.
    const int m0 = cut_start_[block], m1 = cut_start_[block + 1];
    forces_.add_listed(p, box, nl_, cut_.data() + m0, m1 - m0, cut_fx_.data() + m0, cut_fy_.data() + m0, rep.sums);
    forces_.add_forces(p, box, nl_, b, e, rep.sums);
  } else {  // the whole head at once, last: its forces from the cut, kept since, and from its own pairs
    for (std::size_t m = 0; m < cut_.size(); ++m) {
      p.fx[cut_[m].owner] += cut_fx_[m];
      p.fy[cut_[m].owner] += cut_fy_[m];
    }
    forces_.add_listed(p, box, nl_, inner_.data(), static_cast<int>(inner_.size()), nullptr, nullptr, rep.sums);
    b = 0;
    e = std::min(np, head_ * kBlock);
  }
  for (int bb = b; bb < e; bb += kBlock) {
    const int ee = std::min(e, bb + kBlock);
    integrator_->correct(p, dt_, bb, ee);
    if (hook) hook(p, bb, ee);
    if (next_box) next.add(predict_block(p, *next_box, t_next, bb, ee));
  }
}

int Dynamics::step_two(Particles& p, std::int64_t n, StepReport rep[2], const BlockHook& hook_n,
                       const BlockHook& hook_n1, bool predict_next) {
  Motion motion;
  if (!prepare(p, n, rep[0], motion)) return 1;
  if (planned_build_ != nl_.builds()) plan_two_steps(p);
  const double t1 = (n + 1) * dt_, t2 = (n + 2) * dt_;
  LeesEdwardsBox box1 = box_, box2 = box_;
  box1.set_time(t1);
  box2.set_time(t2);
  // Over one step a disk moves relative to the flow by at most dt (|c| + shear_rate |x - x0|), with
  // |x - x0| below the skin; twice the fastest disk's |c| covers its acceleration within the step.
  const double step_bound = dt_ * (2.0 * std::sqrt(motion.c2) + std::abs(box_.shear_rate()) * nl_.skin());
  const double u_next = std::sqrt(motion.u2) + step_bound;
  if (lag_ < 0 || !motion.with_speed || nl_.rebuild_due(u_next * u_next, box1, t1)) {
    sweep_one(p, n, rep[0], hook_n, true);
    return 1;
  }
  const int np = p.size(), nb = (np + kBlock - 1) / kBlock;
  Motion first, second;
  for (int it = 0; it < nb + lag_; ++it) {
    if (it < nb) {
      const int b = it * kBlock, e = std::min(np, b + kBlock);
      forces_.add_forces(p, box_, nl_, b, e, rep[0].sums);
      integrator_->correct(p, dt_, b, e);
      if (hook_n) hook_n(p, b, e);
      first.add(predict_block(p, box1, t1, b, e));
    }
    // Step n+1 of the block whose partners (at most lag_ blocks on) have all been predicted to it.
    const int c = it - lag_;
    if (c >= head_ && c < nb) finish_second(p, c, rep[1], box1, hook_n1, predict_next ? &box2 : nullptr, t2, second);
  }
  if (!std::isfinite(first.u2)) {
    rep[1].failure = "non-finite disk position";
    return 2;
  }
  if (nl_.rebuild_due(first.u2, box1, t1)) {  // the bound above failed: a disk more than doubled its speed
    rep[1].failure = "a disk moved more than twice its speed's worth in one step, beyond the neighbour-list skin "
                     "(unstable: dt too large?)";
    return 2;
  }
  finish_second(p, 0, rep[1], box1, hook_n1, predict_next ? &box2 : nullptr, t2, second);
  box_ = predict_next ? box2 : box1;
  if (predict_next) {
    predicted_ = true;
    predicted_step_ = n + 2;
    predicted_motion_ = second;
  }
  return 2;
}

}  // namespace wetgran::engine
