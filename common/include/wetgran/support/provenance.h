// Provenance (docs/result-format.md, provenance): which program made a document, where and when. Results
// (wgsim) carry it with their start and end, fit documents (wgsim fit, the daemon) with the time they were
// computed.
#pragma once

#include <chrono>
#include <string>

#include <nlohmann/json.hpp>

namespace wetgran {

// {"engine_version", "build": {"commit", "compiler", "type"}, "host"}: the engine version, the build (the
// commit at configure time, the compiler, the build type) and this machine's host name.
nlohmann::json build_provenance();

// "2026-12-16T17:40:05Z"
std::string utc_time(std::chrono::system_clock::time_point t);

// The provenance of an analysis document (a fit): build_provenance() and "computed_at", the time `t`.
nlohmann::json computed_provenance(std::chrono::system_clock::time_point t);

}  // namespace wetgran
