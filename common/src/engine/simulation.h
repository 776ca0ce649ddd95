// Simulation: the protocol of one run (paper §III.B): pack, drive to the end of the run -- shear to the
// total strain, or the cosine field for the total time (docs/engine.md, Protocols) --, snapshots over
// [strain_skip, strain], window averages between snapshots, the energy ledger, stability guards, and for
// the cosine protocol the flow amplitude V and the arrest of the flow, for the stress protocol the shear rate's
// feedback law, its start-up and arrest; checkpoints of all that at step boundaries, and the continuation from
// one (simulation_checkpoint.cpp).
// Internal to the engine; the public entry point is run_simulation (wetgran/engine.h). The benchmark
// drives setup() and step() directly to time the real per-step work, the tests to read the particles.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "engine/arrest_watch.h"
#include "engine/capillary_bridge.h"
#include "engine/checkpoint.h"
#include "engine/cosine_field.h"
#include "engine/dynamics.h"
#include "engine/energy_ledger.h"
#include "engine/hertz_repulsion.h"
#include "engine/integrator.h"
#include "engine/lees_edwards_box.h"
#include "engine/neighbor_list.h"
#include "engine/pair_forces.h"
#include "engine/particles.h"
#include "engine/run_length.h"
#include "engine/state_stream.h"
#include "engine/step_schedule.h"
#include "engine/stress_control.h"
#include "engine/stripe_profile.h"
#include "engine/time_step.h"
#include "wetgran/engine.h"

namespace wetgran::engine {

// A numerical failure: the reason names the step, the time and the quantity.
struct Failure {
  std::string reason;
};
// The stop flag was seen: where.
struct Cancelled {
  std::string reason;
};

// Energy-ledger check between snapshots, in steps.
inline constexpr std::int64_t kEnergyCheckEvery = 2000;

class Simulation {
 public:
  Simulation(const RunSpec& spec, const RunControl& control)
      : spec_(spec),
        control_(control),
        box_(spec.L, spec.shear_rate),
        nl_(spec.eps, spec.skin, units::kRadiusLarge),
        forces_(HertzRepulsion(spec.C, spec.alpha, units::kRadiusSmall, units::kRadiusLarge),
                CapillaryBridge{units::kCapillaryForce, spec.eps}, spec.eps > 0.0),
        dt_(time_step_used(spec.dt, spec.dt_factor, spec.C, spec.alpha, spec.shear_rate)),
        dynamics_(box_, nl_, forces_, make_integrator(spec.integrator_name()), dt_),
        cosine_(spec.protocol == Protocol::Cosine),
        stress_(spec.protocol == Protocol::Stress),
        field_(spec),
        stress_control_(spec) {
    dynamics_.set_threads(spec.threads);
    if (cosine_) {
      dynamics_.set_field(&field_);
      block_hook_ = [this](const Particles& p, int b, int e, int t) {
        if (t == 0 && dynamics_.threads() == 1) {
          prof_.add(p, box_, b, e);
          field_.measure(p, b, e);
        } else {
          StripeProfile& q = block_prof_[b / NeighborList::kBlock];
          q.reset();
          q.add(p, box_, b, e);
          field_.measure(p, b, e, block_field_[b / NeighborList::kBlock]);
        }
      };
    }
  }

  // The whole run, from step 0 or, with control.resume_from, from that checkpoint (throws CheckpointError
  // before any step when it is refused).
  RunResult run();
  // Packs, sets velocities, dt and the snapshot schedule; throws Failure, or Cancelled when the stop flag
  // is set (checked during the packing and between the stages).
  void setup(RunResult& res);
  // Advances from step n-1 to n with every per-step observable; throws Failure.
  void step(std::int64_t n);
  int particle_count() const { return p_.size(); }
  // The particles after the last step (after most steps already predicted to the next one, see step()).
  const Particles& particles() const { return p_; }
  std::int64_t neighbor_builds() const { return nl_.builds(); }
  // The neighbour list with the last force evaluation's pair forces and bridge flags.
  const NeighborList& neighbor_list() const { return nl_; }
  // The checkpoint bytes of the state after the last completed step of run() (or after setup() and
  // step() calls, as the benchmark makes them), with this history.
  std::string checkpoint(const CheckpointHistory& history) const;
  // CPU seconds of all the run's threads: the calling thread's clock plus the team's other threads.
  double cpu_seconds() const;

 private:
  // Whether run() reads the corrected particle state after step n (snapshot, ledger check, skip, end).
  bool state_read_after(std::int64_t n) const;
  // The per-step bookkeeping of step n from its report and stripe sums (ledger, window, guards).
  void absorb(std::int64_t n, const StepReport& rep);
  // The power of the drive at the last force evaluation and corrected velocities: the shear's
  // -shear_rate L^2 Pi_xy^ideal (the box's rate: the stress protocol's of the last step), or the cosine field's
  // sum_i F_i' v_y,i (F_c D / tau).
  double drive_power() const {
    return cosine_ ? field_.power() : -box_.shear_rate() * (prof_.ideal_xy() + sums_.wxy);
  }
  // The reported sigma_xy of the last step (kinetic part relative to the stripe means plus contact; units.h).
  double shear_stress() const { return -(prof_.kin_xy() + sums_.wxy) / (spec_.L * spec_.L); }
  // Stress protocol, before step n: the feedback law's rate for the step, its kick into the velocities and
  // the box driven at it; throws Failure when the rate runs away.
  void drive_stress(std::int64_t n);
  // The summary of a finished run from its snapshots and the run's sums (means, ruptures, the protocol's
  // rates and events, the energy balance, the frame).
  void summarize(RunResult& res) const;
  // The step schedule of the spec: steps, skip step, snapshot steps, the arrest watch's sampling.
  void schedule();
  // The state after step_ as bytes, and back (checkpoint state; simulation_checkpoint.cpp). restore_state
  // throws CheckpointError when the bytes do not fit this run.
  void save_state(StateWriter& w) const;
  void restore_state(StateReader& r);
  // Opens and restores a checkpoint into this freshly constructed simulation; throws CheckpointError.
  void resume(std::string_view bytes);
  // Restores the final checkpoint of the run this one extends (RunControl::continue_from); throws
  // CheckpointError when this run does not extend it or the bytes are not its final state.
  void continue_run(const Continuation& from);
  // run()'s bookkeeping after step n: the skip step's marks, the snapshots due (which restart the window
  // sums) or, without one, the energy check.
  void after_step(RunResult& res, std::int64_t n);
  // The result's closing summary once the steps end: neighbour rebuilds, the summary of a run that ended ok,
  // the largest energy error.
  void close_result(RunResult& res) const;
  void take_snapshot(RunResult& res, std::int64_t n);
  double energy_now(const StripeProfile& prof, PairSums* out = nullptr) const;
  void check_energy(std::int64_t n, double energy);
  [[noreturn]] void fail(std::int64_t n, const std::string& what) const;
  bool stop_requested() const { return control_.stop && control_.stop->load(std::memory_order_relaxed); }
  Frame make_frame() const;
  // sigma (units.h) of a pressure-like sum Pi L^2.
  Stress sigma_of(double pxx, double pxy, double pyy) const;
  Stress stress_of(double kxx, double kxy, double kyy, const PairSums& c, Stress* kin, Stress* con) const;

  RunSpec spec_;
  RunControl control_;
  // The result built so far, the last completed step, the snapshots taken so far, and what came before a
  // resume (timings, resume steps).
  RunResult res_;
  std::int64_t step_ = 0;
  std::size_t next_snap_ = 0;
  bool resumed_ = false;
  CheckpointHistory history_;
  Particles p_;
  LeesEdwardsBox box_;
  NeighborList nl_;
  PairForces forces_;
  double dt_;
  Dynamics dynamics_;
  bool cosine_, stress_;
  CosineField field_;  // in the dynamics of a cosine run only
  StressControl stress_control_;  // drives the box of a stress run only
  // The last step's stripe sums (and a cosine run's field power and V), filled block by block while each
  // block is in cache; with threads, each block's sums are kept apart and merged into prof_ (field_) in block
  // order after the step, as one thread adds them: the same bits for every thread count.
  Dynamics::ThreadBlockHook block_hook_ = [this](const Particles& p, int b, int e, int) {
    if (dynamics_.threads() == 1) return prof_.add(p, box_, b, e);
    StripeProfile& q = block_prof_[b / NeighborList::kBlock];
    q.reset();
    q.add(p, box_, b, e);
  };
  EnergyLedger ledger_;
  StripeProfile prof_;
  std::vector<StripeProfile> block_prof_;       // with threads: one per list block
  std::vector<CosineField::Sums> block_field_;  // with threads: one per list block of a cosine run
  PairSums sums_;
  double time_scale_ = 1;  // time per unit strain (1/shear_rate, or 1 when unsheared)
  std::int64_t steps_total_ = 0, ruptures_ = 0;
  std::vector<std::int64_t> snapshot_steps_;
  std::int64_t skip_step_ = 0;
  // Window accumulators since the previous snapshot. Steps up to window_from_ (the first of several snapshots,
  // or strain_skip when there is one snapshot) enter no window, so the windows tile the measured interval.
  std::int64_t window_from_ = 0;
  Stress win_stress_;
  StripeArray win_vy_{};
  double win_V_ = 0;
  std::int64_t win_steps_ = 0;
  // Cosine protocol: the sum of V over the steps of [time_skip, time] and their count, the arrest. The stress
  // protocol sums its shear rate there, and the watch reads the boundary's displacement.
  double V_sum_ = 0;
  std::int64_t V_steps_ = 0;
  ArrestWatch arrest_;
  // Ledger at the start of the measured interval.
  double skip_work_ = 0, skip_energy_ = 0;
  std::int64_t skip_ruptures_ = 0;
  double energy_error_max_ = 0;
};

}  // namespace wetgran::engine
