// The run filters of GET /v1/runs (state, protocol, phi, eps, L, shear_rate, sweep) from the query: the one
// reader of them, which GET /v1/export shares. The point filters are read by the run-parameter table.
#pragma once

#include <string>
#include <vector>

#include "query.h"
#include "store.h"

namespace wetgran::server {

// The names of the filter parameters, in the order the routes declare them.
std::vector<std::string> run_filter_names();

// Absent parameters select every value. Malformed: 400; out of range or an unknown state: 422, naming it.
RunFilter run_filter_from_query(const Query& q);

}  // namespace wetgran::server
