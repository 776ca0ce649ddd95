// Exponential back-off for retrying an operation that keeps failing: after the n-th failure in a row
// the next attempt is due min(first * 2^(n-1), cap) later; a success resets it.
#pragma once

#include <algorithm>
#include <chrono>

namespace wetgran::server {

class Backoff {
 public:
  using Clock = std::chrono::steady_clock;

  Backoff(Clock::duration first, Clock::duration cap) : first_(first), cap_(cap) {}

  void failed(Clock::time_point now = Clock::now()) {
    ++failures_;
    next_ = now + delay();
  }
  void reset() { failures_ = 0; }

  bool active() const { return failures_ > 0; }
  int failures() const { return failures_; }
  // The wait after the latest failure (first when none).
  Clock::duration delay() const {
    Clock::duration d = first_;
    for (int i = 1; i < failures_ && d < cap_; ++i) d *= 2;
    return std::min(d, cap_);
  }
  // When the next attempt is due (only meaningful while active()).
  Clock::time_point next_at() const { return next_; }

 private:
  Clock::duration first_, cap_;
  int failures_ = 0;
  Clock::time_point next_{};
};

}  // namespace wetgran::server
