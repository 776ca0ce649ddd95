// Which done runs an analysis of a point takes (docs/analysis.md, Which runs a fit takes): the runs the run
// filters select, less every run superseded by a continuation. A run that was extended (POST
// /v1/runs/{id}/extend) and its continuation share one trajectory, so of each chain of extensions only the
// longest done run counts (then the latest); the others are superseded in every analysis, whatever the
// filters, so that no trajectory is counted twice.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include "store/store.h"

namespace wetgran::server {

struct SelectedRuns {
  std::vector<RunRow> runs;   // done runs the filters select and no continuation supersedes, in seq order
  std::set<std::string> ids;  // their ids
  std::vector<RunRow> superseded;  // done runs the filters select that a continuation supersedes
};

// The done runs of the protocol and point (phi, eps, L) of `f` (each absent: all) that a continuation
// supersedes, each with the id of the run that counts instead: the longest done run of its chain.
std::map<std::string, std::string> superseded_runs(Store& store, const RunFilter& f);

// The done runs of `filter` (its state is ignored: done), lineage applied among the done runs of its
// protocol and point (phi, eps, L).
SelectedRuns select_done_runs(Store& store, RunFilter filter);

}  // namespace wetgran::server
