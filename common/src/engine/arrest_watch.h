// ArrestWatch: the arrest criterion of the cosine protocol (docs/engine.md, Protocols). The flow has
// arrested at t_a when no bridge ruptures during (t_a, t_a + arrest_window]; t_a is the time of the last
// rupture before the first such rupture-free interval (t = 0 when none happened before it). In steps: the
// first step n with n - m >= window_steps, m the step of the last rupture (0 if none), gives t_a = m dt.
// Later ruptures change nothing: the run goes on to its end, and the arrest stays the first one.
#pragma once

#include <cstdint>

namespace wetgran::engine {

class ArrestWatch {
 public:
  // window_steps >= 1: arrest_window in steps (run_length.h, steps_for_time).
  explicit ArrestWatch(std::int64_t window_steps = 1) : window_steps_(window_steps) {}

  // Step n (n = 1, 2, ... in order) with the ruptures of its force evaluation.
  void add(std::int64_t n, std::int64_t ruptures) {
    if (arrested_) return;
    if (ruptures > 0) {
      last_rupture_step_ = n;
    } else if (n - last_rupture_step_ >= window_steps_) {
      arrested_ = true;
    }
  }
  bool arrested() const { return arrested_; }
  // The step of t_a (meaningful when arrested()).
  std::int64_t arrest_step() const { return last_rupture_step_; }

 private:
  std::int64_t window_steps_;
  std::int64_t last_rupture_step_ = 0;
  bool arrested_ = false;
};

}  // namespace wetgran::engine
