// ArrestWatch: the arrest criterion of the cosine and the stress protocol (docs/engine.md, Protocols). The flow
// is read from a displacement X(t) = integral of V dt (D): of the cosine mode (V the flow amplitude), or of the
// Lees-Edwards boundary (V = shear_rate L, X = strain L). A flowing state
// moves X steadily, a jammed one only rattles about a fixed X and slips now and then by a fraction of D.
// The flow is *sustained* at time t when X moved by at least kFlowDistance during the arrest_window that
// ends at t (from t = 0 for t shorter than a window): a rate of kFlowDistance / arrest_window. t_f is the
// last time the flow was sustained; the run has arrested when t_f lies at least one arrest_window before
// the end of the run, and it arrested at t_a, the first pause after the start of that last sustained window:
// the first time from which X moves less than kArrestDistance during the next arrest_window *
// kArrestDistance / kFlowDistance (a rate below the sustained one; 2 tau at the default window). A slip
// that moves X by less than kFlowDistance within a window does not make the flow sustained, so it moves
// neither t_f nor t_a; a flow that starts again does. A pause and more flow within the last sustained
// window read as a stop at that pause. A run in
// which the flow was never sustained arrested at t_a = 0 (it never flowed) once it lasted a window. Only
// the end of the run decides: a packing that pauses and flows again, or that stops and is set flowing
// again by a rising force, has not arrested. Rupture counts are not used: in this model nothing but a
// rupture dissipates energy, so a jammed packing keeps rattling and breaks a bridge now and then.
// X is sampled every few steps (at least 64 samples per arrest_window, at most kMaxSamples in a run);
// t_a and t_f are resolved to one sample interval.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "engine/state_stream.h"

namespace wetgran::engine {

// The displacement of the cosine mode within one arrest_window above which the flow is sustained (D): a
// flowing state near F_c moves X by several D per window of the default 20 tau, a jammed packing's slips
// by 0.1-0.3 D now and then.
inline constexpr double kFlowDistance = 1.0;
// What X may move during a pause (D): arrest_window * kArrestDistance / kFlowDistance of time.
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
    const std::size_t f = last_sustained();
    if (f == kNone) return 0;
    const std::int64_t pause = std::max<std::int64_t>(1, std::llround(window_steps_ * kArrestDistance / kFlowDistance));
    for (std::size_t k = first_at(step_at(f) - window_steps_); k < f; ++k) {
      const std::size_t m = first_at(step_at(k) + pause);
      if (m >= samples()) break;
      if (std::abs(x_at(m) - x_at(k)) < kArrestDistance) return step_at(k);
    }
    return step_at(f);
  }
  // The start-up: the first step at which the flow was sustained, -1 when it never was (stress protocol).
  std::int64_t first_sustained_step() const {
    for (std::size_t k = 0; k < samples(); ++k)
      if (sustained(k)) return step_at(k);
    return -1;
  }
  bool arrested() const {
    const std::size_t f = last_sustained();
    return last_step_ - (f == kNone ? 0 : step_at(f)) >= window_steps_;
  }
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
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);

  // The samples and, after them, the last step added when it is not one (index samples()).
  std::size_t samples() const { return steps_.size() + (!steps_.empty() && last_step_ > steps_.back() ? 1 : 0); }
  std::int64_t step_at(std::size_t k) const { return k < steps_.size() ? steps_[k] : last_step_; }
  double x_at(std::size_t k) const { return k < x_.size() ? x_[k] : X_; }
  // Whether the flow was sustained at sample k: X moved kFlowDistance since the window's start.
  // The first sample at or after `step` (samples() when there is none).
  std::size_t first_at(std::int64_t step) const {
    const auto j = static_cast<std::size_t>(std::lower_bound(steps_.begin(), steps_.end(), step) - steps_.begin());
    if (j < steps_.size()) return j;
    return step <= last_step_ ? steps_.size() : samples();  // the last step added, or none
  }
  bool sustained(std::size_t k) const {
    return std::abs(x_at(k) - x_at(first_at(step_at(k) - window_steps_))) >= kFlowDistance;
  }
  // The last sample at which the flow was sustained, kNone when it never was.
  std::size_t last_sustained() const {
    for (std::size_t k = samples(); k-- > 0;)
      if (sustained(k)) return k;
    return kNone;
  }

  std::int64_t window_steps_ = 1, every_ = 1;
  double dt_ = 0;
  double X_ = 0, V_prev_ = 0;
  std::int64_t last_step_ = 0;
  std::vector<std::int64_t> steps_;
  std::vector<double> x_;
};

}  // namespace wetgran::engine
