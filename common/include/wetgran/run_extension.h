// Extending a run (docs/engine.md, Extending a run): a longer run that continues the trajectory of a finished
// one. Its snapshots keep the parent's spacing h = (strain - strain_skip) / (snapshots - 1) (the snapshots
// include both ends), so it ends k >= 1 spacings later, at strain + k h, with snapshots + k snapshots; every
// other parameter is the parent's. Those are exactly the parameters of a fresh run, and the engine continues
// the parent's final state to the bit-identical result of that fresh run (RunControl::continue_from).
// "strain" is a cosine run's time (run_spec.h).
#pragma once

#include <string>

#include "wetgran/run_spec.h"

namespace wetgran {

// The child of `parent` that ends at `strain` (a cosine run's time). Throws ValidationError naming the field:
// the run length ("strain" or "time") when strain is not parent.strain + k h for an integer k >= 1 within 1e-9
// (the message gives h and the two nearest allowed values); the run length or "snapshots", whichever range
// binds, when it is beyond the longest extension those ranges allow (the message gives the allowed values from
// strain + h up to that one); "snapshots" when the parent has a single snapshot (no spacing).
RunSpec extended_run(const RunSpec& parent, double strain);

// Why `child` is not an extension of `parent` (empty: it is): it differs in another parameter than the run
// length and the snapshot count, is not longer, or does not keep the snapshot spacing.
std::string extension_mismatch(const RunSpec& parent, const RunSpec& child);

// The name of the run-length parameter of the spec's protocol: "strain" or "time".
const char* run_length_name(const RunSpec& spec);

}  // namespace wetgran
