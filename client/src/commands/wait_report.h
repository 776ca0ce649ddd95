// --wait of submit, sweep and retry: a progress line per id on a terminal, then the final state.
#pragma once

#include <string>
#include <vector>

#include "context.h"

namespace wgclient {

// Waits for every id; prints one final line each on stderr (and, with --json, the final documents on
// stdout). Returns 0 when every run ended done, 1 when any failed or was cancelled.
int wait_and_report(const Context& ctx, const std::vector<std::string>& ids);

}  // namespace wgclient
