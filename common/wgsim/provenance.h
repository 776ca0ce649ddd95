// The provenance wgsim writes into every result ("provenance", docs/result-format.md): the engine version,
// the build (commit at configure time, compiler, build type), the host and the run's start and end (UTC).
// The build facts come from compile definitions that common/CMakeLists.txt sets on the wgsim target.
#pragma once

#include <unistd.h>

#include <chrono>
#include <ctime>
#include <string>

#include <nlohmann/json.hpp>

#include "wetgran/run_spec.h"

#ifndef WG_BUILD_COMMIT
#define WG_BUILD_COMMIT "unknown"
#endif
#ifndef WG_BUILD_COMPILER
#define WG_BUILD_COMPILER "unknown"
#endif
#ifndef WG_BUILD_TYPE
#define WG_BUILD_TYPE "unknown"
#endif

namespace wgsim {

// "2026-12-16T17:40:05Z"
inline std::string utc_time(std::chrono::system_clock::time_point t) {
  const std::time_t s = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&s, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

inline std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

inline nlohmann::json provenance(std::chrono::system_clock::time_point started,
                                 std::chrono::system_clock::time_point finished) {
  return {{"engine_version", wetgran::kEngineVersion},
          {"build", {{"commit", WG_BUILD_COMMIT}, {"compiler", WG_BUILD_COMPILER}, {"type", WG_BUILD_TYPE}}},
          {"host", host_name()},
          {"started_at", utc_time(started)},
          {"finished_at", utc_time(finished)}};
}

}  // namespace wgsim
