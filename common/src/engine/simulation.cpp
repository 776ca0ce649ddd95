#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "engine/bridge_stress.h"
#include "engine/checkpoint_schedule.h"
#include "engine/flow_shape.h"
#include "engine/packing.h"
#include "engine/random.h"
#include "engine/simulation.h"
#include "wetgran/cosine_force.h"
#include "wetgran/parameters/run_parameters.h"
#include "wetgran/stress_target.h"
#include "wetgran/support/cpu_clock.h"

namespace wetgran::engine {

[[noreturn]] void Simulation::fail(std::int64_t n, const std::string& what) const {
  char buf[96];
  if (cosine_) {
    std::snprintf(buf, sizeof buf, "step %lld (t = %.6g): ", static_cast<long long>(n), n * dt_);
  } else if (stress_) {
    std::snprintf(buf, sizeof buf, "step %lld (t = %.6g, strain %.6g): ", static_cast<long long>(n), n * dt_,
                  stress_control_.strain());
  } else {
    std::snprintf(buf, sizeof buf, "step %lld (t = %.6g, strain %.6g): ", static_cast<long long>(n), n * dt_,
                  n * dt_ / time_scale_);
  }
  throw Failure{buf + what};
}

Stress Simulation::sigma_of(double pxx, double pxy, double pyy) const {
  const double a = 1.0 / (spec_.L * spec_.L);
  // Pi is pressure-like; sigma_xy = -Pi_xy (units.h).
  return {pxx * a, -pxy * a, -pxy * a, pyy * a};
}

Stress Simulation::stress_of(double kxx, double kxy, double kyy, const PairSums& c, Stress* kin,
                             Stress* con) const {
  const Stress k = sigma_of(kxx, kxy, kyy);
  const Stress w = sigma_of(c.wxx, c.wxy, c.wyy);
  if (kin) *kin = k;
  if (con) *con = w;
  return {k.xx + w.xx, k.xy + w.xy, k.yx + w.yx, k.yy + w.yy};
}

double Simulation::energy_now(const StripeProfile& prof, PairSums* out) const {
  const PairSums e = forces_.energy_only(p_, box_, nl_);
  if (out) *out = e;
  return prof.peculiar_kinetic_energy() + e.elastic + e.capillary;
}

void Simulation::check_energy(std::int64_t n, double energy) {
  const double dissipated = spec_.eps * ruptures_;
  const double res = ledger_.residual(energy, dissipated);
  const double rel = std::abs(res) / ledger_.scale(dissipated, p_.size());
  if (!std::isfinite(rel)) fail(n, "non-finite energy in the ledger");
  energy_error_max_ = std::max(energy_error_max_, rel);
  if (rel > spec_.energy_tol) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "energy_tol reached: the energy-ledger error %.3g exceeds energy_tol %.3g (residual %.4g F_c D, "
                  "dt %.4g)",
                  rel, spec_.energy_tol, res, dt_);
    fail(n, buf);
  }
}

void Simulation::setup(RunResult& res) {
  Random rng(spec_.seed);
  const PackingReport pack = pack_disks(p_, spec_.L, spec_.phi, rng, control_.stop);
  if (pack.cancelled) throw Cancelled{"cancelled during the initial packing"};
  if (!pack.failure.empty()) throw Failure{pack.failure};
  const int n = p_.size();
  res.N = n;
  res.N_small = n / 2;
  res.N_large = n - n / 2;
  res.phi_actual = pack.phi_actual;
  res.n_a = n / (spec_.L * spec_.L);
  if (!pack.converged && pack.max_overlap > 0.05 * units::kRadiusSmall) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "initial packing at phi %.4g did not relax: max overlap %.3g D after %d FIRE steps",
                  spec_.phi, pack.max_overlap, pack.iterations);
    throw Failure{buf};
  }
  // Ideal profile plus small noise of zero mean (no net momentum from the noise). The ideal profile is zero
  // when shear_rate = 0: a cosine run starts from the noise alone, and its force (force_start of a ramp)
  // sets it flowing.
  double mx = 0, my = 0, mt = 0;
  for (int i = 0; i < n; ++i) {
    p_.vx[i] = spec_.velocity_noise * rng.normal();
    p_.vy[i] = spec_.velocity_noise * rng.normal();
    mx += p_.mass[i] * p_.vx[i];
    my += p_.mass[i] * p_.vy[i];
    mt += p_.mass[i];
  }
  for (int i = 0; i < n; ++i) {
    p_.vx[i] -= mx / mt;
    p_.vy[i] += box_.ideal_vy(p_.x[i]) - my / mt;
  }

  schedule();
  res.dt = dt_;

  if (stop_requested()) throw Cancelled{"cancelled after the initial packing"};
  const StepReport start = dynamics_.start(p_);
  if (!start.failure.empty()) fail(0, start.failure);
  sums_ = start.sums;
  prof_.accumulate(p_, box_);
  if (cosine_) {
    field_.measure(p_, 0, n);
    arrest_.start(field_.flow_amplitude());
  }
  if (stress_) arrest_.start(0.0);  // the box starts at rest
  const double e0 = energy_now(prof_);
  ledger_.start(e0, drive_power());
  if (skip_step_ == 0) skip_energy_ = e0;
  if ((cosine_ || stress_) && skip_step_ == 0) {
    V_sum_ += cosine_ ? field_.flow_amplitude() : 0.0;
    ++V_steps_;
  }
}

void Simulation::drive_stress(std::int64_t n) {
  const double change = stress_control_.advance((n - 1) * dt_, shear_stress(), dt_);
  const double rate = stress_control_.shear_rate();
  // The shear_rate parameter's bound: the automatic dt resolves collisions at impact speeds up to 1 + 2 rate.
  const double top = run_parameter("shear_rate").range.hi;
  if (!std::isfinite(rate) || std::abs(rate) > top) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "the shear rate %.4g left [-%g, %g]: the imposed stress exceeds what the packing resists",
                  rate, top, top);
    fail(n, buf);
  }
  stress_control_.kick(p_, change);
  box_.drive(rate, stress_control_.strain());
}

void Simulation::schedule() {
  const StepSchedule s = step_schedule(spec_, dt_);
  time_scale_ = s.time_scale;
  steps_total_ = s.steps_total;
  skip_step_ = s.skip_step;
  snapshot_steps_ = s.snapshot_steps;
  window_from_ = s.window_from;
  arrest_ = ArrestWatch(s.arrest_window_steps, steps_total_, dt_);
}

bool Simulation::state_read_after(std::int64_t n) const {
  return n >= steps_total_ || n == skip_step_ || n % kEnergyCheckEvery == 0 ||
         std::binary_search(snapshot_steps_.begin(), snapshot_steps_.end(), n);
}

void Simulation::step(std::int64_t n) {
  prof_.reset();
  if (dynamics_.threads() > 1) {
    const std::size_t blocks = (p_.size() + NeighborList::kBlock - 1) / NeighborList::kBlock;
    block_prof_.resize(blocks);
    if (cosine_) block_field_.resize(blocks);
  }
  // After most steps nothing reads the particles before the next step: predict it in the same pass. Not in a
  // stress run: the next step's rate depends on this step's stress and kicks the velocities before the
  // prediction.
  if (stress_) drive_stress(n);
  const StepReport rep = dynamics_.step_on_threads(p_, n, block_hook_, !stress_ && !state_read_after(n));
  if (dynamics_.threads() > 1) {
    for (const auto& b : block_prof_) prof_.merge(b);
    for (const auto& b : block_field_) field_.add(b);
  }
  absorb(n, rep);
}

double Simulation::cpu_seconds() const { return support::thread_cpu_seconds() + dynamics_.worker_cpu_seconds(); }

void Simulation::absorb(std::int64_t n, const StepReport& rep) {
  if (!rep.failure.empty()) fail(n, rep.failure);
  sums_ = rep.sums;
  ruptures_ += sums_.ruptures;

  if (sums_.max_overlap > spec_.max_overlap * units::kRadiusSmall) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "overlap %.4g D exceeds max_overlap %.3g R_s = %.4g D; dt %.4g too large or C %.3g too small",
                  sums_.max_overlap, spec_.max_overlap, spec_.max_overlap * units::kRadiusSmall, dt_, spec_.C);
    fail(n, buf);
  }
  if (spec_.window && n > window_from_) {
    const Stress s = stress_of(prof_.kin_xx(), prof_.kin_xy(), prof_.kin_yy(), sums_, nullptr, nullptr);
    win_stress_.xx += s.xx;
    win_stress_.xy += s.xy;
    win_stress_.yx += s.yx;
    win_stress_.yy += s.yy;
    for (int k = 0; k < units::kStripes; ++k) win_vy_[k] += prof_.stripe_vy(box_, k);
    if (cosine_) win_V_ += field_.flow_amplitude();
    ++win_steps_;
  }
  if (cosine_) {
    if (n >= skip_step_) {
      V_sum_ += field_.flow_amplitude();
      ++V_steps_;
    }
    arrest_.add(n, field_.flow_amplitude());
  } else if (stress_) {
    if (n >= skip_step_) {
      V_sum_ += box_.shear_rate();
      ++V_steps_;
    }
    arrest_.add(n, box_.shear_rate() * spec_.L);
  }
  const double power = drive_power();
  if (!std::isfinite(power + sums_.wxx + sums_.wyy)) fail(n, "non-finite force or velocity");
  ledger_.add_power(power, dt_);
}

void Simulation::take_snapshot(RunResult& res, std::int64_t n) {
  Snapshot snap;
  snap.time = n * dt_;
  snap.strain = stress_ ? stress_control_.strain() : snap.time / time_scale_;
  if (cosine_) {
    snap.force = field_force_at(spec_, snap.time);
    snap.V = field_.flow_amplitude();
  }
  if (stress_) {
    snap.shear_rate = box_.shear_rate();
    snap.stress_target = stress_target_at(spec_, snap.time);
  }
  snap.stress = stress_of(prof_.kin_xx(), prof_.kin_xy(), prof_.kin_yy(), sums_, &snap.kinetic, &snap.contact);
  if (forces_.wet()) {
    const Virial b = bridge_virial(p_, box_, nl_, forces_.bridge());
    snap.capillary = sigma_of(b.xx, b.xy, b.yy);
  }
  if (spec_.profiles) prof_.fill(box_, snap);
  if (spec_.fine_stripes > 0) snap.fine_v_y = fine_velocity_profile(p_, spec_.L, spec_.fine_stripes);
  snap.bridges = forces_.wet() ? nl_.bridge_count() : 0;
  snap.ruptures = ruptures_;
  PairSums e;
  const double energy = energy_now(prof_, &e);
  snap.energy.kinetic = prof_.peculiar_kinetic_energy();
  snap.energy.elastic = e.elastic;
  snap.energy.capillary = e.capillary;
  snap.energy.total = energy;
  snap.energy.work = ledger_.work();
  snap.energy.dissipated = spec_.eps * ruptures_;
  snap.energy.residual = ledger_.residual(energy, snap.energy.dissipated);
  if (spec_.window && win_steps_ > 0) {
    snap.has_window = true;
    const double inv = 1.0 / win_steps_;
    snap.window_stress = {win_stress_.xx * inv, win_stress_.xy * inv, win_stress_.yx * inv, win_stress_.yy * inv};
    for (int k = 0; k < units::kStripes; ++k) snap.window_v_y[k] = win_vy_[k] * inv;
    snap.window_V = win_V_ * inv;
    snap.window_steps = win_steps_;
  }
  check_energy(n, energy);
  res.snapshots.push_back(std::move(snap));
}

Frame Simulation::make_frame() const {
  Frame f;
  f.L = spec_.L;
  f.offset = box_.offset();
  f.x.assign(p_.x.begin(), p_.x.end());
  f.y.assign(p_.y.begin(), p_.y.end());
  f.r.assign(p_.radius.begin(), p_.radius.end());
  for (std::size_t k = 0; k < nl_.partner.size(); ++k)
    if (nl_.bridged[k]) f.bridges.push_back({nl_.owner[k], nl_.partner[k]});
  for (const auto& c : forces_.contacts(p_, box_, nl_)) f.forces.push_back({c.i, c.j, c.f});
  return f;
}

void Simulation::summarize(RunResult& res) const {
  auto& m = res.summary;
  const double ns = static_cast<double>(res.snapshots.size());
  const double nw = static_cast<double>(
      std::count_if(res.snapshots.begin(), res.snapshots.end(), [](const Snapshot& s) { return s.has_window; }));
  double bridges = 0;
  for (const auto& s : res.snapshots) {
    m.stress_mean.xx += s.stress.xx / ns;
    m.stress_mean.xy += s.stress.xy / ns;
    m.stress_mean.yx += s.stress.yx / ns;
    m.stress_mean.yy += s.stress.yy / ns;
    if (s.has_window) {
      m.window_stress_mean.xx += s.window_stress.xx / nw;
      m.window_stress_mean.xy += s.window_stress.xy / nw;
      m.window_stress_mean.yx += s.window_stress.yx / nw;
      m.window_stress_mean.yy += s.window_stress.yy / nw;
    }
    bridges += s.bridges / ns;
  }
  m.bridges_mean = res.N > 0 ? bridges / res.N : 0;
  m.ruptures = ruptures_ - skip_ruptures_;
  // strain and strain_skip of a cosine run are its time and time_skip (run_spec.h).
  const double measured = spec_.strain - spec_.strain_skip;
  if (cosine_) {
    m.rupture_rate = measured > 0 ? m.ruptures / measured : 0;
    m.V_mean = V_steps_ > 0 ? V_sum_ / V_steps_ : 0;
    if (m.V_mean != 0 && res.N > 0) m.nu_flow = m.rupture_rate / (res.N * 4.0 * std::abs(m.V_mean) / spec_.L);
    if (spec_.fine_stripes > 0) m.flow_shape = flow_shape(res.snapshots, spec_.L, m.V_mean, m.rupture_rate, res.N);
    if (arrest_.arrested()) {
      const double t_a = arrest_.arrest_step() * dt_;
      m.arrest = {true, t_a, field_force_at(spec_, t_a)};
    }
  } else if (stress_) {
    m.shear_rate_mean = V_steps_ > 0 ? V_sum_ / V_steps_ : 0;
    m.strain = stress_control_.strain();
    const auto event_at = [this](std::int64_t step) {
      const double t = step * dt_;
      return RunResult::Summary::StressEvent{true, t, stress_target_at(spec_, t)};
    };
    if (arrest_.arrested()) m.stress_arrest = event_at(arrest_.arrest_step());
    if (const std::int64_t s = arrest_.first_sustained_step(); s >= 0) m.startup = event_at(s);
  } else {
    m.nu_measured = res.N > 0 && measured > 0 ? m.ruptures / (res.N * measured) : 0;
  }
  const double work = ledger_.work() - skip_work_;
  if (!res.snapshots.empty() && std::abs(work) > 0) {
    const double de = res.snapshots.back().energy.total - skip_energy_;
    m.energy_balance_residual = (work - spec_.eps * m.ruptures - de) / work;
  }
  if (spec_.frame) res.frame = make_frame();
}

void Simulation::after_step(RunResult& res, std::int64_t n) {
  if (n == skip_step_) {
    skip_work_ = ledger_.work();
    skip_ruptures_ = ruptures_;
    skip_energy_ = energy_now(prof_);
  }
  bool snapped = false;
  while (next_snap_ < snapshot_steps_.size() && snapshot_steps_[next_snap_] == n) {
    take_snapshot(res, n);
    ++next_snap_;
    snapped = true;
  }
  if (snapped) {
    win_stress_ = {};
    win_vy_ = {};
    win_V_ = 0;
    win_steps_ = 0;
  } else if (n % kEnergyCheckEvery == 0) {
    check_energy(n, energy_now(prof_));
  }
}

void Simulation::close_result(RunResult& res) const {
  res.neighbor_rebuilds = nl_.builds();
  if (res.status == RunStatus::Ok) summarize(res);
  res.summary.energy_error_max = energy_error_max_;
}

namespace {

// The run's timings (s), added up over the parts of a resumed run: `before` holds those of the earlier parts
// (read when asked, as a resume sets them), the clocks count from this part's start.
class RunClock {
 public:
  RunClock(const Simulation& sim, const CheckpointHistory& before)
      : sim_(sim), before_(before), wall0_(std::chrono::steady_clock::now()), cpu0_(sim.cpu_seconds()) {}

  double wall() const {
    return before_.wall_seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
  }
  double cpu() const { return before_.cpu_seconds + (sim_.cpu_seconds() - cpu0_); }
  // The history a checkpoint taken now saves.
  CheckpointHistory history_now() const {
    CheckpointHistory h = before_;
    h.cpu_seconds = cpu();
    h.wall_seconds = wall();
    return h;
  }

 private:
  const Simulation& sim_;
  const CheckpointHistory& before_;
  std::chrono::steady_clock::time_point wall0_;
  double cpu0_;
};

}  // namespace

RunResult Simulation::run() {
  RunResult& res = res_;
  res.params = spec_;
  res.pair_kernel = std::string(pair_kernel_name(forces_.kernel()));
  const RunClock clock(*this, history_);
  if (control_.resume_from) resume(*control_.resume_from);
  else if (control_.continue_from) continue_run(*control_.continue_from);
  res.continued_from = history_.continued_from;
  CheckpointSchedule checkpoints(control_.checkpoint_every_cpu_seconds, control_.checkpoint_every_steps,
                                 [this] { return cpu_seconds(); }, dynamics_.threads());
  auto hand_out_checkpoint = [&](std::int64_t n) {
    const std::string bytes = checkpoint(clock.history_now());
    control_.on_checkpoint(n, bytes);
    checkpoints.restart();
  };
  std::int64_t n = step_;
  try {
    if (!resumed_) setup(res);
    const std::int64_t progress_every = std::max<std::int64_t>(1, steps_total_ / 200);
    for (n = step_ + 1; n <= steps_total_; ++n) {
      step(n);
      after_step(res, n);
      step_ = n;  // a step boundary: what a checkpoint saves is complete
      const bool checkpointing = control_.on_checkpoint && n < steps_total_;
      if (stop_requested()) {  // every step: at large N one step alone takes a good fraction of a second
        if (checkpointing) hand_out_checkpoint(n);
        res.status = RunStatus::Cancelled;
        res.error = "cancelled at step " + std::to_string(n);
        break;
      }
      if (checkpointing && checkpoints.due(n)) hand_out_checkpoint(n);
      if (n == steps_total_ && control_.on_final_checkpoint)
        control_.on_final_checkpoint(checkpoint(clock.history_now()));
      if (control_.on_progress && (n % progress_every == 0 || n == steps_total_)) {
        control_.on_progress(Progress{static_cast<double>(n) / steps_total_, n, steps_total_, clock.wall()});
      }
    }
    res.steps = std::min(n, steps_total_);
  } catch (const Failure& f) {
    res.status = RunStatus::Failed;
    res.error = f.reason;
    res.steps = n;
  } catch (const Cancelled& c) {
    res.status = RunStatus::Cancelled;
    res.error = c.reason;
    res.steps = 0;
  }
  close_result(res);
  res.cpu_seconds = clock.cpu();
  res.wall_seconds = clock.wall();
  return std::move(res);
}

}  // namespace wetgran::engine

namespace wetgran {

RunResult run_simulation(const RunSpec& spec, const RunControl& control) {
  spec.validate();
  engine::Simulation sim(spec, control);
  return sim.run();
}

}  // namespace wetgran
