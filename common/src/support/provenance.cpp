#include "wetgran/support/provenance.h"

#include <unistd.h>

#include <ctime>

#include "wetgran/run/run_spec.h"

// Set by common/CMakeLists.txt on this file.
#ifndef WG_BUILD_COMMIT
#define WG_BUILD_COMMIT "unknown"
#endif
#ifndef WG_BUILD_COMPILER
#define WG_BUILD_COMPILER "unknown"
#endif
#ifndef WG_BUILD_TYPE
#define WG_BUILD_TYPE "unknown"
#endif

namespace wetgran {
namespace {

std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

}  // namespace

nlohmann::json build_provenance() {
  return {{"engine_version", kEngineVersion},
          {"build", {{"commit", WG_BUILD_COMMIT}, {"compiler", WG_BUILD_COMPILER}, {"type", WG_BUILD_TYPE}}},
          {"host", host_name()}};
}

std::string utc_time(std::chrono::system_clock::time_point t) {
  const std::time_t s = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&s, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

nlohmann::json computed_provenance(std::chrono::system_clock::time_point t) {
  nlohmann::json p = build_provenance();
  p["computed_at"] = utc_time(t);
  return p;
}

}  // namespace wetgran
