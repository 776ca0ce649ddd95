// A run result as JSON without what may differ between runs that simulated the same thing: the timings (CPU
// and wall time are measured, not computed) and the record of the resumes.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "wetgran/run/run_result.h"

namespace wetgran::test {

inline std::string physics(const RunResult& r) {
  nlohmann::json j = to_json(r);
  j.erase("cpu_seconds");
  j.erase("wall_seconds");
  j.erase("resumed_at_steps");
  return j.dump();
}

}  // namespace wetgran::test
