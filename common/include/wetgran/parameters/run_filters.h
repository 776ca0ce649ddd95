// The run filters that choose among the runs of a point (docs/api.md, GET /v1/runs and Analysis): sweep, study
// and the protocol options of the run-parameter table (is_protocol_option), defined once for the daemon's
// query reader and wgclient's options.
#pragma once

#include <string>
#include <vector>

namespace wetgran {

// sweep, study, then the protocol options in table order, but for one named like an analysis option (window),
// which the analysis routes read as that option.
std::vector<std::string> run_selection_names();

}  // namespace wetgran
