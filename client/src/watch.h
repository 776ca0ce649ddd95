// Waiting for runs and sweeps: polls their status until nothing is queued or running. On a terminal
// (Context::live) the caller's view is redrawn on every poll; elsewhere nothing is drawn and the
// caller prints the final statuses.
#pragma once

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "context.h"
#include "run_status.h"

namespace wgclient {

// Lines to draw for the current statuses (and the terminal width).
using View = std::function<std::string(const std::vector<Status>&, int width)>;

struct WatchOptions {
  std::chrono::milliseconds interval{500};
  bool keep_view = false;  // leave the last view on screen (status --watch) instead of erasing it (--wait)
};

// Returns the statuses once every id is finished. ETAs of sweeps are refined from the progress seen
// while watching.
std::vector<Status> watch(const Context& ctx, const std::vector<std::string>& ids, const View& view,
                          const WatchOptions& options);

}  // namespace wgclient
