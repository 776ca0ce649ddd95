// The OpenAPI 3.1 description of the API, served at /v1/openapi.json. Source: server/openapi/openapi.json,
// embedded at build time (server/embed_text.cmake); the parameter sections (the RunParams and
// RunSubmission properties, the sweep grid fields, the query parameters of /v1/runs, /v1/fits,
// /v1/shear-bands, /v1/critical-forces, /v1/universality and /v1/export that are run filters, run parameters
// or analysis options) are generated from the parameter tables and the run filters (run_filter_query.h).
#pragma once

#include <string>
#include <string_view>

namespace wetgran::server {

std::string_view openapi_text();  // the file as embedded
const std::string& openapi_document();  // the file with the generated parameter sections, as served

}  // namespace wetgran::server
