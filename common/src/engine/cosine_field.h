// CosineField: the body force of the cosine protocol (docs/engine.md, Protocols). At a force evaluation
// at time t every disk i feels, along y,
//   F_i' = F(t) cos(2 pi x_i / L) - (1/N) sum_j F(t) cos(2 pi x_j / L)
// (F(t) from cosine_force.h, in F_c per disk; the cosine from periodic_cosine.h, the sum over j in the order
// of summation_order.h): the mean over the disks is removed, so the total force
// stays zero and the total momentum keeps its initial zero. The field never enters the pair loop: the
// step evaluates it once over all disks at the step's predicted positions, then adds it block by block
// to the finished pair forces before the correction (dynamics.cpp).
//
// After the correction, measure() sums, at the corrected velocities and the cosines of the force
// evaluation, the field's power sum_i F_i' v_y,i (F_c D / tau) and the flow amplitude
// V = (2/N) sum_i v_y,i cos(2 pi x_i / L) (D / tau; V > 0 for a flow along the force).
#pragma once

#include <vector>

#include "engine/particles.h"
#include "engine/state_stream.h"
#include "wetgran/run/run_spec.h"

namespace wetgran::engine {

// F_i' of a disk whose cosine is c, under F(t) = F with the mean `mean` removed.
inline double field_disk_force(double F, double c, double mean) { return F * c - mean; }

class CosineField {
 public:
  // The box side and F(t) of `spec` (force_amplitude, force_start, ramp_time).
  explicit CosineField(const RunSpec& spec) : spec_(spec) {}

  // F(t) and each disk's cosine at the positions of p (all disks, in their current order), and the mean
  // force; clears the sums of measure(). F_i' = F cos_i - mean is formed where it is used (disk_force).
  void evaluate(const Particles& p, double t);
  // Adds F_i' to p.fy of disks [begin, end) (in the order of the last evaluate).
  void add_to(Particles& p, int begin, int end) const;
  // Adds disks [begin, end) to the power and flow-amplitude sums of this evaluation.
  void measure(const Particles& p, int begin, int end);
  // The same sums kept apart, for one block of a run with threads (dynamics.h): measure(p, begin, end, into)
  // sets `into` to the sums of disks [begin, end); add() then adds a block's sums to this evaluation's, in
  // block order, as measure(p, begin, end) does block after block.
  struct Sums {
    double power = 0, vcos = 0;
    Sums& operator+=(const Sums& o) {
      power += o.power;
      vcos += o.vcos;
      return *this;
    }
  };
  void measure(const Particles& p, int begin, int end, Sums& into) const;
  void add(const Sums& s) {
    power_ += s.power;
    vcos_ += s.vcos;
  }

  double force() const { return force_; }            // F(t) of the last evaluation
  double mean_force() const { return mean_; }        // the mean removed, (1/N) sum_j F cos(2 pi x_j / L)
  double disk_force(int i) const { return field_disk_force(force_, cos_[i], mean_); }  // F_i'
  double power() const { return power_; }            // sum_i F_i' v_y,i over the measured disks
  double flow_amplitude() const { return n_ > 0 ? 2.0 * vcos_ / n_ : 0.0; }  // V

  // Checkpoints: what the last evaluation and measurement report. The per-disk cosines and forces are not
  // saved: every step evaluates them again before reading them.
  void save(StateWriter& w) const;
  void restore(StateReader& r);

 private:
  // sum_i F_i' v_y,i and sum_i v_y,i cos(2 pi x_i / L) over disks [begin, end).
  Sums block_sums(const Particles& p, int begin, int end) const;

  RunSpec spec_;
  std::vector<double> cos_;  // each disk's cos(2 pi x_i / L) at the last evaluation
  double force_ = 0, mean_ = 0, power_ = 0, vcos_ = 0;
  int n_ = 0;
};

}  // namespace wetgran::engine
