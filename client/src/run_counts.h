// How many shear runs the daemon holds at a slice (eps, L[, phi]) in each state, by phi (GET /v1/runs). The
// analysis documents (fits, shear bands: of shear runs) count only what they could analyse; these counts say
// what else is there: runs that ended failed or cancelled, runs still to come, and why an answer is empty.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "api.h"
#include "wetgran/run/run_state.h"

namespace wgclient {

struct StateCounts {
  int done = 0, failed = 0, cancelled = 0, queued = 0, running = 0;
  int total() const { return done + failed + cancelled + queued + running; }
  int& operator[](wetgran::RunState s);  // the count of that state
};

using CountsByPhi = std::map<double, StateCounts>;

// The shear runs at (eps, L), and at phi when given, in the given states (all states when empty).
CountsByPhi count_runs(const Api& api, double eps, double L, std::optional<double> phi,
                       const std::vector<wetgran::RunState>& states = {});

// Why an analysis at (eps, L[, phi]) has nothing to show, from the counts of every state at (eps, L):
// "no runs at phi = 0.6 (eps = 0.05, L = 8); the runs at this eps and L are at phi = 0.5 (15 done)", or
// "15 done runs, none with the stripe profiles the uniform-shear filter needs (...)", and what is failed,
// cancelled or still to come.
std::string explain_empty(const CountsByPhi& all_at_eps_L, double eps, double L, std::optional<double> phi,
                          bool window);

}  // namespace wgclient
