// The analysis options of one request (a query string, a command line) as the library's FitOptions: the
// values are keyed by the analysis-option table's names (parameters/analysis_options.h); missing keys take
// the table's defaults.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include "wetgran/analysis/arrest_fit.h"

namespace wetgran::analysis {

// Throws ValidationError naming the option (unknown names too).
FitOptions fit_options_from(const nlohmann::json& values);

}  // namespace wetgran::analysis
