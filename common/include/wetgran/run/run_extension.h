// Extending a run (docs/engine.md, Extending a run): a longer run of the same trajectory as a finished one.
// When it ends k >= 1 whole snapshot spacings h = (strain - strain_skip) / (snapshots - 1) later (the snapshots
// include both ends), at strain + k h with snapshots + k snapshots, it keeps the parent's snapshots, and the
// engine continues the parent's final state to the bit-identical result of that fresh run
// (RunControl::continue_from). Any other longer length is met too: k is rounded to the nearest whole number
// (at least 1), the snapshots are respaced evenly up to the length asked, and the run is computed from the
// start. Every other parameter is the parent's. "strain" is a cosine run's time (run_spec.h).
#pragma once

#include <string>

#include "wetgran/run/run_spec.h"

namespace wetgran {

// The child of `parent` that ends at `strain` (a cosine run's time), with snapshots + k snapshots, k the
// nearest whole number (>= 1) of spacings h between the two lengths. Throws ValidationError naming the field:
// the run length ("strain" or "time") when strain is not longer than the parent's; the run length or
// "snapshots", whichever range binds, when it is beyond the longest extension those ranges allow (the message
// gives the allowed values from strain + h up to that one); "snapshots" when the parent has a single snapshot
// (no spacing).
RunSpec extended_run(const RunSpec& parent, double strain);

// Empty when `child` keeps the parent's snapshot spacing (it continues the parent's final state); else one
// sentence saying that its length is off the parent's grid, its snapshot count and spacing, and that it is
// computed from the start.
std::string extension_note(const RunSpec& parent, const RunSpec& child);

// Why `child` is not an extension of `parent` (empty: it is): it differs in another parameter than the run
// length and the snapshot count, is not longer, or does not keep the snapshot spacing.
std::string extension_mismatch(const RunSpec& parent, const RunSpec& child);

// The name of the run-length parameter of the spec's protocol: "strain" or "time".
const char* run_length_name(const RunSpec& spec);

}  // namespace wetgran
