// The OpenAPI components of the analysis documents, generated from their field tables
// (wetgran/support/document.h), so that the schema the daemon serves names what it sends.
#include "api/openapi_documents.h"

#include "api/acceptance_answer.h"
#include "api/export_documents.h"
#include "api/health_answer.h"
#include "api/study_answers.h"
#include "wetgran/analysis/answers.h"
#include "wetgran/analysis/critical_documents.h"
#include "wetgran/analysis/critical_force.h"
#include "wetgran/analysis/critical_survival.h"
#include "wetgran/analysis/stress_flow_curve.h"
#include "wetgran/analysis/option_sets.h"
#include "wetgran/analysis/universality.h"

namespace wetgran::server {

nlohmann::json document_components() {
  return {{"CriticalForce", document::json_schema<analysis::CriticalForce>()},
          {"StressFlowCurve", document::json_schema<analysis::StressFlowCurve>()},
          {"Universality", document::json_schema<analysis::Universality>()},
          {"PendingRuns", document::json_schema<analysis::PendingRuns>()},
          {"OptionChoice", document::json_schema<analysis::OptionChoice>()},
          {"Fit", document::json_schema<analysis::FitAnswer>()},
          {"FitList", document::json_schema<analysis::FitAnswers>()},
          {"ShearBands", document::json_schema<analysis::ShearBandsAnswer>()},
          {"Filter", document::json_schema<analysis::FilterEcho>()},
          {"ForceSurvival", document::json_schema<analysis::ForceSurvival>()},
          {"CriticalEstimate", document::json_schema<analysis::CriticalEstimate>()},
          {"CriticalAction", document::json_schema<analysis::CriticalAction>()},
          {"Health", document::json_schema<HealthAnswer>()},
          {"ExportColumns", document::json_schema<ExportColumnsAnswer>()},
          {"ExportMetadata", document::json_schema<ExportMetadata>()},
          {"Study", document::json_schema<SigmaAStudyAnswer>()},
          {"CriticalForceStudy", document::json_schema<CriticalStudyAnswer>()},
          {"Acceptance", document::json_schema<AcceptanceAnswer>()}};
}

std::string with_document_components(std::string_view openapi) {
  nlohmann::ordered_json d = nlohmann::ordered_json::parse(openapi);
  auto& schemas = d["components"]["schemas"];
  const nlohmann::json components = document_components();
  for (const auto& [name, schema] : components.items()) schemas[name] = nlohmann::ordered_json(schema);
  return d.dump(1) + "\n";
}

}  // namespace wetgran::server
