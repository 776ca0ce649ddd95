// The Simulation's checkpoint state (docs/engine.md, Checkpoints): everything a continuation reads, in one
// fixed order. What the run's parameters determine (dt, the step schedule, the force laws) is computed anew
// by the resumed run and not saved; nothing draws random numbers after the initial packing, so there is no
// generator state either.
#include <algorithm>
#include <cmath>
#include <utility>

#include "engine/packing.h"
#include "engine/simulation.h"
#include "wetgran/run/run_extension.h"

namespace wetgran::engine {
namespace {

void put(StateWriter& w, const Stress& s) {
  for (double v : {s.xx, s.xy, s.yx, s.yy}) w.put(v);
}
void get(StateReader& r, Stress& s) {
  for (double* v : {&s.xx, &s.xy, &s.yx, &s.yy}) r.get(*v);
}

void put(StateWriter& w, const PairSums& s) {
  for (double v : {s.wxx, s.wxy, s.wyy, s.max_overlap, s.elastic, s.capillary}) w.put(v);
  w.put(s.formations);
  w.put(s.ruptures);
}
void get(StateReader& r, PairSums& s) {
  for (double* v : {&s.wxx, &s.wxy, &s.wyy, &s.max_overlap, &s.elastic, &s.capillary}) r.get(*v);
  r.get(s.formations);
  r.get(s.ruptures);
}

// A stress run's snapshots also hold the shear rate and the imposed stress (`stress`); the other protocols'
// encoding does not have them.
void put(StateWriter& w, const Snapshot& s, bool stress) {
  for (double v : {s.strain, s.time, s.force, s.V}) w.put(v);
  if (stress) {
    w.put(s.shear_rate);
    w.put(s.stress_target);
  }
  for (const Stress* t : {&s.stress, &s.kinetic, &s.contact, &s.capillary}) put(w, *t);
  w.put<std::uint8_t>(s.has_profiles);
  for (const StripeArray* a : {&s.v_y, &s.density, &s.density_small, &s.density_large, &s.temperature}) w.put(*a);
  w.put(s.bridges);
  w.put(s.ruptures);
  const auto& e = s.energy;
  for (double v : {e.kinetic, e.elastic, e.capillary, e.total, e.work, e.dissipated, e.residual}) w.put(v);
  w.put<std::uint8_t>(s.has_window);
  put(w, s.window_stress);
  w.put(s.window_v_y);
  w.put(s.window_V);
  w.put(s.window_steps);
}
void get(StateReader& r, Snapshot& s, bool stress) {
  for (double* v : {&s.strain, &s.time, &s.force, &s.V}) r.get(*v);
  if (stress) {
    r.get(s.shear_rate);
    r.get(s.stress_target);
  }
  for (Stress* t : {&s.stress, &s.kinetic, &s.contact, &s.capillary}) get(r, *t);
  s.has_profiles = r.get<std::uint8_t>() != 0;
  for (StripeArray* a : {&s.v_y, &s.density, &s.density_small, &s.density_large, &s.temperature}) r.get(*a);
  r.get(s.bridges);
  r.get(s.ruptures);
  auto& e = s.energy;
  for (double* v : {&e.kinetic, &e.elastic, &e.capillary, &e.total, &e.work, &e.dissipated, &e.residual}) r.get(*v);
  s.has_window = r.get<std::uint8_t>() != 0;
  get(r, s.window_stress);
  r.get(s.window_v_y);
  r.get(s.window_V);
  r.get(s.window_steps);
}

}  // namespace

void Simulation::save_state(StateWriter& w) const {
  w.put(step_);
  w.put<std::uint64_t>(next_snap_);
  // The result so far: what setup() filled in, and the snapshots taken.
  w.put(res_.N);
  w.put(res_.N_small);
  w.put(res_.N_large);
  w.put(res_.phi_actual);
  w.put(res_.n_a);
  w.put(res_.dt);
  w.put<std::uint64_t>(res_.snapshots.size());
  for (const auto& s : res_.snapshots) put(w, s, stress_);
  // The system: disks, box, list with its bridges, the integrator's pending prediction, the field.
  p_.save(w);
  box_.save(w);
  nl_.save(w);
  dynamics_.save(w);
  field_.save(w);
  // The measurements under way.
  ledger_.save(w);
  prof_.save(w);
  put(w, sums_);
  w.put(ruptures_);
  put(w, win_stress_);
  w.put(win_vy_);
  w.put(win_V_);
  w.put(win_steps_);
  w.put(V_sum_);
  w.put(V_steps_);
  arrest_.save(w);
  w.put(skip_work_);
  w.put(skip_energy_);
  w.put(skip_ruptures_);
  w.put(energy_error_max_);
  // A stress run: the feedback law's rate and strain (the box's rate and offset follow from them) and the
  // strain at the list's last build.
  if (stress_) {
    stress_control_.save(w);
    w.put(nl_.build_strain());
  }
}

void Simulation::restore_state(StateReader& r) {
  r.get(step_);
  next_snap_ = r.get<std::uint64_t>();
  r.get(res_.N);
  r.get(res_.N_small);
  r.get(res_.N_large);
  r.get(res_.phi_actual);
  r.get(res_.n_a);
  r.get(res_.dt);
  // The disk count follows from the box and the packing fraction: a state of another count is refused before
  // its arrays are allocated.
  const int disks = disk_count(spec_.phi, spec_.L);
  if (res_.N != disks) StateReader::fail(std::to_string(res_.N) + " disks, not the run's " + std::to_string(disks));
  const std::size_t integrator_arrays = spec_.integrator == wetgran::Integrator::Gear5 ? 8 : 0;
  const auto snapshots = r.get<std::uint64_t>();
  if (snapshots != next_snap_ || snapshots > snapshot_steps_.size()) StateReader::fail("the snapshot count");
  res_.snapshots.resize(snapshots);
  for (auto& s : res_.snapshots) get(r, s, stress_);
  p_.restore(r, static_cast<std::size_t>(disks), integrator_arrays);
  box_.restore(r);
  nl_.restore(r, p_.size());
  dynamics_.restore(r);
  field_.restore(r);
  ledger_.restore(r);
  prof_.restore(r);
  get(r, sums_);
  r.get(ruptures_);
  get(r, win_stress_);
  r.get(win_vy_);
  r.get(win_V_);
  r.get(win_steps_);
  r.get(V_sum_);
  r.get(V_steps_);
  arrest_.restore(r);
  r.get(skip_work_);
  r.get(skip_energy_);
  r.get(skip_ruptures_);
  r.get(energy_error_max_);
  if (stress_) {
    stress_control_.restore(r);
    nl_.set_build_strain(r.get<double>());
    if (!std::isfinite(stress_control_.shear_rate()) || !std::isfinite(stress_control_.strain()))
      StateReader::fail("a non-finite shear rate or strain");
    box_.drive(stress_control_.shear_rate(), stress_control_.strain());
  }
  if (r.left() != 0) StateReader::fail(std::to_string(r.left()) + " bytes after the state");

  // What must agree with the run's parameters and with itself.
  if (step_ < 1 || step_ >= steps_total_) StateReader::fail("step " + std::to_string(step_) + " outside the run");
  if (res_.dt != dt_) StateReader::fail("another time step");
  if (p_.size() != res_.N || res_.N_small + res_.N_large != res_.N) StateReader::fail("the disk count");
  if (p_.extra.size() != integrator_arrays) StateReader::fail("another integrator's arrays");
  if (next_snap_ > 0 && snapshot_steps_[next_snap_ - 1] > step_) StateReader::fail("a snapshot after its step");
  if (next_snap_ < snapshot_steps_.size() && snapshot_steps_[next_snap_] <= step_)
    StateReader::fail("a snapshot missing before its step");
}

std::string Simulation::checkpoint(const CheckpointHistory& history) const {
  // About the state's size (the per-disk and per-pair arrays dominate), so that the buffer grows at most once.
  const std::size_t hint = 4096 + p_.size() * (20 + p_.extra.size()) * sizeof(double) + nl_.partner.size() * 9 +
                           res_.snapshots.size() * sizeof(Snapshot);
  return seal_checkpoint(spec_, history, [this](StateWriter& w) { save_state(w); }, hint);
}

void Simulation::resume(std::string_view bytes) {
  const OpenedCheckpoint c = open_checkpoint(spec_, bytes);
  schedule();
  StateReader r(c.state);
  restore_state(r);
  history_ = c.history;
  history_.resumed_at_steps.push_back(step_);
  res_.resumed_at_steps = history_.resumed_at_steps;
  resumed_ = true;
}

void Simulation::continue_run(const Continuation& from) {
  const auto refuse = [](const std::string& why) { throw CheckpointError("continuation refused: " + why); };
  if (const std::string why = extension_mismatch(from.parent, spec_); !why.empty())
    refuse("this run does not extend the parent: " + why);
  const OpenedCheckpoint c = open_checkpoint(from.parent, from.checkpoint);
  schedule();
  // The parent's state holds what it did on its own schedule (same dt: nothing dt depends on differs): that
  // must be the start of this run's, or continuing would not give this run's bits.
  const StepSchedule parent = step_schedule(from.parent, dt_), own = step_schedule(spec_, dt_);
  const std::size_t taken = parent.snapshot_steps.size();
  if (parent.skip_step != own.skip_step || parent.window_from != own.window_from ||
      taken >= own.snapshot_steps.size() ||
      !std::equal(parent.snapshot_steps.begin(), parent.snapshot_steps.end(), own.snapshot_steps.begin()) ||
      own.snapshot_steps[taken] <= parent.steps_total)
    refuse("the parent's snapshot steps are not the first ones of this run");
  if ((cosine_ || stress_) && ArrestWatch::sample_interval(parent.arrest_window_steps, parent.steps_total) !=
                     ArrestWatch::sample_interval(own.arrest_window_steps, own.steps_total))
    refuse("the parent sampled the flow for the arrest at another interval (its arrest_window or length differs)");
  StateReader r(c.state);
  restore_state(r);
  if (step_ != parent.steps_total)
    refuse("the checkpoint is of step " + std::to_string(step_) + ", not of the parent's last step " +
           std::to_string(parent.steps_total));
  history_ = c.history;
  history_.continued_from = spec_hash(from.parent);
  history_.resumed_at_steps.push_back(step_);
  res_.resumed_at_steps = history_.resumed_at_steps;
  resumed_ = true;
}

}  // namespace wetgran::engine
