// The analysis options of the analysis endpoints (/v1/fits, /v1/shear-bands, /v1/runs/{id}/acceptance) from
// the query, by the analysis-option table (parameters/analysis_options.h). The echo in responses is
// analysis::filter_echo_json.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "http/query.h"
#include "wetgran/analysis/arrest_fit.h"
#include "wetgran/analysis/filter.h"

namespace wetgran::server {

// The options named in `names` (absent ones take the table's defaults). Malformed: 400; out of range: 422
// naming the parameter.
analysis::FitOptions analysis_options_from_query(const Query& q, const std::vector<std::string>& names);
// The filter's three: filter, threshold, window.
analysis::FilterOptions filter_from_query(const Query& q);

}  // namespace wetgran::server
