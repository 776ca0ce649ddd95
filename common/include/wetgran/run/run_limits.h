// What the engine can compute: limits on quantities derived from several RunSpec fields together (the
// time step actually used, the number of steps, the overlap the capillary force alone causes, the threads a
// box of that size has work for). Each field
// can be in its own range and the combination still be beyond what the engine can integrate;
// RunSpec::validate() checks these after the per-field ranges, so wgsim, the daemon and sweeps refuse the
// same specs with the same errors. The measurements behind the numbers are in docs/engine.md (Limits).
#pragma once

#include "wetgran/run/run_spec.h"

namespace wetgran {

// Most steps one run may take: ~1e12 steps of even a 2-disk box are months of CPU, and the count stays
// far inside int64 (9.2e18), the type of the engine's step counter.
inline constexpr double kMaxSteps = 1e12;
// Largest time step in tau: the top of the explicit dt's range, also the bound on the automatic dt x
// dt_factor. At the impact speed of the automatic dt (~1 D/tau) a disk then moves at most ~1 D per step.
inline constexpr double kMaxTimeStep = 1.0;
// Fewest steps per collision time (min(t_c, T_s), engine/time_step.h) a run may use, either integrator:
// dt <= 2 collision times. Measured (docs/engine.md, Limits): runs start failing below ~6 steps per
// collision with gear5 and ~2.5 with verlet, and none survived below 1 (dilute dry boxes, where fast
// impacts are rare, got that far). Between the bound and where runs fail they are accepted, and the
// guards end them "failed" at run time. With the automatic dt this is dt_factor <= 100.
inline constexpr double kMinStepsPerCollision = 0.5;

// Throws ValidationError naming the field to change and its allowed range given the other fields.
// Expects the per-field ranges to hold (RunSpec::validate checks them first).
void validate_derived(const RunSpec& s);

}  // namespace wetgran
