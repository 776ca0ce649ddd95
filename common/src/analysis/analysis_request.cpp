#include "wetgran/analysis/analysis_request.h"

#include <nlohmann/json.hpp>

#include "wetgran/parameters/analysis_options.h"
#include "wetgran/validation_error.h"

namespace wetgran::analysis {

FitOptions fit_options_from(const nlohmann::json& values) {
  for (const auto& [key, _] : values.items())
    if (!find_parameter(analysis_options(), key))
      throw ValidationError(key, "is not an analysis option", "the names in GET /v1/defaults or docs/analysis.md");
  const auto value = [&](const char* name) { return analysis_option(name).take(values); };
  FitOptions opt;
  opt.filter.mode = filter_mode_from_string(value("filter").get<std::string>());
  opt.filter.threshold = value("threshold").get<double>();
  opt.filter.use_window = value("window").get<bool>();
  opt.bootstrap_replicas = value("bootstrap").get<int>();
  opt.skip_sparse_rates = value("skip_sparse").get<bool>();
  opt.mix_options = value("mix_options").get<bool>();
  return opt;
}

}  // namespace wetgran::analysis
