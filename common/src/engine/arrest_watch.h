// ArrestWatch: the arrest criterion of the cosine protocol (docs/engine.md, Protocols). The flow is read from
// the displacement of its cosine mode, X(t) = integral of V dt (D; V the flow amplitude): a flowing state
// moves X steadily, a jammed one only rattles about a fixed X. The run has arrested when X stayed within
// kArrestDistance of its final value during at least the last arrest_window of the run; it arrested at t_a,
// the last time X was that far from its final value (0 when it never was: the packing never flowed). Only the
// end of the run counts: a packing that pauses while it starts to move, or that stops and is set flowing
// again by a rising force, has not arrested then. Rupture counts are not used: in this model nothing but a
// rupture dissipates energy, so a jammed packing keeps rattling and breaks a bridge now and then.
// X is sampled every few steps (at least 64 samples per arrest_window, at most kMaxSamples in a run);
// t_a is the sample before X came within the distance, so it is resolved to one sample interval.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "engine/state_stream.h"

namespace wetgran::engine {

// How far the cosine mode may move in the final arrest_window of an arrested run, in D.
inline constexpr double kArrestDistance = 0.1;

class ArrestWatch {
 public:
  static constexpr std::int64_t kMaxSamples = 2'000'000;

  ArrestWatch() = default;
  // window_steps >= 1: arrest_window in steps (run_length.h, steps_for_time); total_steps of the run.
  ArrestWatch(std::int64_t window_steps, std::int64_t total_steps, double dt)
      : window_steps_(window_steps), every_(sample_interval(window_steps, total_steps)), dt_(dt) {
    steps_.push_back(0);
    x_.push_back(0.0);
  }

  // Steps between the samples of X in a run of total_steps with that window.
  static std::int64_t sample_interval(std::int64_t window_steps, std::int64_t total_steps) {
    return std::max<std::int64_t>({1, window_steps / 64, total_steps / kMaxSamples + 1});
  }

  // The flow amplitude at t = 0.
  void start(double V) { V_prev_ = V; }
  // Step n (n = 1, 2, ... in order) with the flow amplitude V at its end (trapezoidal in time).
  void add(std::int64_t n, double V) {
    X_ += 0.5 * dt_ * (V_prev_ + V);
    V_prev_ = V;
    last_step_ = n;
    if (n % every_ == 0) {
      steps_.push_back(n);
      x_.push_back(X_);
    }
  }
  // The step of t_a as seen up to the last step added, and whether the run has arrested.
  std::int64_t arrest_step() const {
    for (std::size_t k = x_.size(); k-- > 0;)
      if (std::abs(X_ - x_[k]) >= kArrestDistance) return steps_[k];
    return 0;
  }
  bool arrested() const { return last_step_ - arrest_step() >= window_steps_; }
  double displacement() const { return X_; }  // X at the last step added (D)

  // Checkpoints: what add() changes (the constructor's arguments come from the run's parameters).
  void save(StateWriter& w) const {
    w.put(X_);
    w.put(V_prev_);
    w.put(last_step_);
    w.put(steps_);
    w.put(x_);
  }
  void restore(StateReader& r) {
    r.get(X_);
    r.get(V_prev_);
    r.get(last_step_);
    r.get(steps_);
    r.get(x_);
    if (steps_.size() != x_.size()) StateReader::fail("arrest watch samples");
  }

 private:
  std::int64_t window_steps_ = 1, every_ = 1;
  double dt_ = 0;
  double X_ = 0, V_prev_ = 0;
  std::int64_t last_step_ = 0;
  std::vector<std::int64_t> steps_;
  std::vector<double> x_;
};

}  // namespace wetgran::engine
