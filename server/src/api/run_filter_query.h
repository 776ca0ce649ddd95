// The run filters from the query: the one reader of them, shared by GET /v1/runs, GET /v1/export and the
// analysis routes (/v1/fits, /v1/shear-bands, /v1/critical-forces, /v1/universality). They are the point
// (phi, eps, L, shear_rate), state, protocol, sweep, study and every protocol option of the run-parameter table
// (is_protocol_option: strain, snapshots, C, alpha, integrator, dt, ...), each read as that table says.
#pragma once

#include <string>
#include <vector>

#include "http/query.h"
#include "store/store.h"

namespace wetgran::server {

// The filters that choose among the runs of a point (wetgran/parameters/run_filters.h).
std::vector<std::string> run_selection_names();

// Every filter: state, protocol, phi, eps, L, shear_rate, then run_selection_names().
std::vector<std::string> run_filter_names();

// Absent parameters select every value. Malformed: 400; out of range or an unknown state: 422, naming it.
RunFilter run_filter_from_query(const Query& q);

// A text that differs whenever the filters select other runs (a cache key).
std::string run_filter_key(const RunFilter& f);

}  // namespace wetgran::server
