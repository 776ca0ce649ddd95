#include "wetgran/parameters/defaults_document.h"

#include "wetgran/parameters/analysis_options.h"
#include "wetgran/parameters/protocol_presets.h"
#include "wetgran/parameters/run_parameters.h"
#include "wetgran/run/run_spec.h"

namespace wetgran {

nlohmann::json defaults_document() {
  nlohmann::json j;
  j["engine_version"] = kEngineVersion;
  for (const auto& [key, table] : {std::pair{"run_parameters", &run_parameters()}, {"analysis_options", &analysis_options()}}) {
    j[key] = nlohmann::json::array();
    for (const auto& p : *table) j[key].push_back(p.describe());
  }
  j["presets"] = describe_presets();
  return j;
}

}  // namespace wetgran
