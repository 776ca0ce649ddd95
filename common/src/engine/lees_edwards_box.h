// LeesEdwardsBox: square box [0,L)^2, periodic in y, Lees-Edwards (sliding) images in x.
// Conventions (also in wetgran/units.h): the image at x + L is displaced by +offset in y and moves
// with +shear_rate*L in y. Velocities are lab-frame; the ideal profile is v_y = shear_rate (x - L/2).
// A box of the shear protocol has a fixed rate and its offset follows from the time. The stress protocol
// drives it (drive): the rate is set before each step and the offset follows the accumulated strain
// (stress_control.h); set_time then leaves them as driven.
#pragma once

#include <cmath>

#include "engine/state_stream.h"

namespace wetgran::engine {

class LeesEdwardsBox {
 public:
  LeesEdwardsBox(double L, double shear_rate) : L_(L), inv_L_(1.0 / L), half_L_(0.5 * L), shear_rate_(shear_rate) {}

  double L() const { return L_; }
  double shear_rate() const { return shear_rate_; }
  double offset() const { return offset_; }
  // Offset Delta(t) = shear_rate L t mod L, kept in [0, L); a driven box keeps its offset.
  void set_time(double t) {
    if (driven_) return;
    offset_ = std::fmod(shear_rate_ * L_ * t, L_);
    if (offset_ < 0) offset_ += L_;
  }
  // The stress protocol: from now on the box has this rate and the offset strain L mod L (strain: the
  // accumulated strain at the time of the positions the box wraps next).
  void drive(double shear_rate, double strain) {
    driven_ = true;
    shear_rate_ = shear_rate;
    strain_ = strain;
    offset_ = std::fmod(strain * L_, L_);
    if (offset_ < 0) offset_ += L_;
  }
  // The strain of the affine flow between a list build at (t0, strain0) and now at t: shear_rate (t - t0)
  // for a fixed rate, the driven box's strain less strain0 (the strain at that build).
  double strain_since(double t0, double strain0, double t) const {
    return driven_ ? strain_ - strain0 : shear_rate_ * (t - t0);
  }
  double strain() const { return strain_; }  // a driven box's accumulated strain (0 otherwise)
  // Checkpoints: the offset (L and the shear rate come from the run's parameters).
  void save(StateWriter& w) const { w.put(offset_); }
  void restore(StateReader& r) { r.get(offset_); }
  double ideal_vy(double x) const { return shear_rate_ * (x - half_L_); }

  // Minimum-image separation r_j - r_i, given the raw difference of primary-box coordinates.
  void min_image(double& dx, double& dy) const {
    if (dx > half_L_) {
      dx -= L_;
      dy -= offset_;
    } else if (dx < -half_L_) {
      dx += L_;
      dy += offset_;
    }
    dy = wrap_periodic(dy);
  }

  // Nearest periodic copy of a y separation, |d| < 2.5 L on entry (branches: no libm call in the pair loop).
  double wrap_periodic(double d) const {
    if (d > half_L_) {
      d -= L_;
      if (d > half_L_) d -= L_;
    } else if (d < -half_L_) {
      d += L_;
      if (d < -half_L_) d += L_;
    }
    return d;
  }

  // Bring a disk back into the primary box. Crossing x = L re-enters at x - L with y -= offset and
  // v_y -= shear_rate L (the reverse at x = 0). Returns -1, 0, +1: the image shift applied in x (in L).
  // One image shift only: a disk that moved more than L in x in one step stays outside [0, L), and the
  // neighbour-list build reports it (a clamp here would hide the jump).
  int wrap(double& x, double& y, double& vy) const {
    int shift = 0;
    if (x >= L_) {
      x -= L_;
      y -= offset_;
      vy -= shear_rate_ * L_;
      shift = 1;
    } else if (x < 0.0) {
      x += L_;
      y += offset_;
      vy += shear_rate_ * L_;
      shift = -1;
      if (x >= L_) x = std::nextafter(L_, 0.0);  // a tiny negative x + L rounded up to L
    }
    if (y >= L_ || y < 0.0) y -= L_ * std::floor(y * inv_L_);
    if (y >= L_) y = 0.0;  // round-off of a tiny negative y
    return shift;
  }

 private:
  double L_, inv_L_, half_L_, shear_rate_;
  double offset_ = 0.0;
  bool driven_ = false;
  double strain_ = 0.0;
};

}  // namespace wetgran::engine
