// The response components of server/openapi/openapi.json that describe documents with a field table (the
// analysis documents CriticalForce, StressFlowCurve, Universality and ForceSurvival, the critical-force
// bracket and plan CriticalEstimate and CriticalAction, the answers Fit, FitList and ShearBands and their parts
// PendingRuns, OptionChoice and Filter, and the daemon's Health, ExportColumns, ExportMetadata, Study,
// CriticalForceStudy and Acceptance) come from those tables. The committed file holds them as generated:
// wg_openapi_documents writes them, and a test fails when the file differs from what the tables give.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace wetgran::server {

// {component name: JSON Schema} of every document with a table.
nlohmann::json document_components();

// The OpenAPI text with those components replaced, every other byte kept (one-space indent, key order as
// in the file).
std::string with_document_components(std::string_view openapi);

}  // namespace wetgran::server
