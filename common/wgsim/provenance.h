// The provenance wgsim writes into every result ("provenance", docs/result-format.md): the build's
// (wetgran/support/provenance.h) with the run's start and end (UTC).
#pragma once

#include <chrono>

#include <nlohmann/json.hpp>

#include "wetgran/support/provenance.h"

namespace wgsim {

inline nlohmann::json provenance(std::chrono::system_clock::time_point started,
                                 std::chrono::system_clock::time_point finished) {
  nlohmann::json p = wetgran::build_provenance();
  p["started_at"] = wetgran::utc_time(started);
  p["finished_at"] = wetgran::utc_time(finished);
  return p;
}

}  // namespace wgsim
