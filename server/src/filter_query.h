// The uniform-shear filter options of the analysis endpoints (/v1/fits, /v1/shear-bands,
// /v1/runs/{id}/acceptance) from the query: filter (local|amplitude), threshold, window; and their echo
// in responses.
#pragma once

#include <nlohmann/json.hpp>

#include "query.h"
#include "wetgran/analysis/filter.h"

namespace wetgran::server {

// Missing parameters take the defaults of analysis::FilterOptions, the threshold that of the stored
// digests. Out of range: 422 naming the parameter.
analysis::FilterOptions filter_from_query(const Query& q);

// {mode, threshold, window}
nlohmann::json filter_echo(const analysis::FilterOptions& f);

}  // namespace wetgran::server
