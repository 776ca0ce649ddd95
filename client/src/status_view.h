// How statuses are shown: the tables of `status` and `list`, and the one-line progress of --wait.
#pragma once

#include <string>
#include <vector>

#include "format.h"
#include "run_status.h"

namespace wgclient {

// ID STATE PROGRESS ETA CPU PROTOCOL PHI EPS RATE FORCE L SEED ERROR (RATE of shear runs, FORCE the
// force_amplitude of cosine runs); bars: draw a progress bar in PROGRESS.
Table run_table(const std::vector<Status>& runs, bool bars);
// ID STATE PROGRESS ETA CPU RUNS DONE RUNNING QUEUED FAILED CANCELLED GRID: each state in its own column.
Table sweep_table(const std::vector<Status>& sweeps, bool bars);
// Runs first, then sweeps, each table only if it has rows.
std::string status_tables(const std::vector<Status>& all, bool bars);

// "run 0123abcd…: [#####.....] 52%  running  ETA 12s" (sweeps add their counts).
std::string progress_line(const Status& s, int width);
// After the wait: "run 0123…: done, 0.8s CPU" / "sweep s3: 18 runs done, 2 failed, 54s CPU".
std::string final_line(const Status& s);

// "phi=0.7 eps=0.05 shear_rate=0.01,0.02 L=20 seeds=4" (and protocol= and preset= when the request names them):
// a sweep's request in brief.
std::string grid_summary(const nlohmann::json& request);

}  // namespace wgclient
