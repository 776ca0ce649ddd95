// The export's documents that describe its columns (docs/api.md, Export): GET /v1/export/columns (the data
// dictionary of a layout) and the metadata document of an export (format=json-meta), described by their field
// tables (wetgran/support/document.h), from which their writers, readers and the ExportColumns and
// ExportMetadata components of the OpenAPI document come.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/export_columns.h"
#include "wetgran/analysis/filter.h"
#include "wetgran/run/run_spec.h"
#include "wetgran/support/document.h"

namespace wetgran::server {

// One column of the data dictionary.
struct ColumnEntry {
  std::string name, unit, description;
};

// The dictionary of `columns`, in order.
std::vector<ColumnEntry> column_entries(const std::vector<ExportColumn>& columns);

// GET /v1/export/columns: the columns of an export of runs of `protocol`, a row per snapshot or per run.
struct ExportColumnsAnswer {
  Protocol protocol = Protocol::Shear;
  ExportPer per = ExportPer::Snapshot;
  bool stripe_profiles = false;
  std::vector<ColumnEntry> columns;
};

// format=json-meta: what selected the export's rows and decided `accepted`, and its columns.
struct ExportMetadata {
  Protocol protocol = Protocol::Shear;
  ExportPer per = ExportPer::Snapshot;
  bool stripe_profiles = false;
  std::map<std::string, std::string> selection;   // the selector and run filters as the query gave them
  std::optional<analysis::FilterOptions> acceptance;  // none for runs the filter does not judge
  std::string accepted_rule, superseded_rule;
  std::vector<ColumnEntry> columns;
  nlohmann::json provenance;
};

const document::Table<ColumnEntry>& document_table(document::Tag<ColumnEntry>);
const document::Table<ExportColumnsAnswer>& document_table(document::Tag<ExportColumnsAnswer>);
const document::Table<ExportMetadata>& document_table(document::Tag<ExportMetadata>);

}  // namespace wetgran::server
