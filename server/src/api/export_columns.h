// The columns of the tidy export (GET /v1/export, wgclient export and wgclient fetch --format csv): the one
// definition of their names, order, units and meanings, from which the export writes its rows and
// GET /v1/export/columns and the export's metadata document (format=json-meta) write the data dictionary
// (export_documents.h).
// Units: wetgran/units.h names; "" for a dimensionless number, a name or a flag.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "wetgran/parameters/parameter.h"
#include "wetgran/run/run_spec.h"
#include "wetgran/support/enum_names.h"

namespace wetgran::server {

enum class ExportPer { Snapshot, Run };
inline constexpr auto kExportPerNames = enum_names<ExportPer>("per", {{ExportPer::Snapshot, "snapshot"}, {ExportPer::Run, "run"}});

// What a column holds: a field of the stored result, a run parameter, or what the export adds.
enum class ColumnSource {
  RunId,         // the run's id
  SweepId,       // the sweep asked for, else the run's sweeps separated by spaces
  Parent,        // the run this run extends
  SupersededBy,  // the continuation an analysis counts instead of this run
  Parameter,     // a run parameter (`parameter`)
  SnapshotIndex, // 0-based index of the snapshot in the result
  Field,         // the result's (per run) or the snapshot's (per snapshot) value at `pointer`
  Judged,        // shear, per snapshot: the filter could judge the snapshot
  Accepted,      // shear: per snapshot the verdict (false when not judged); per run the count of accepted
  MaxDeviation,  // shear, per snapshot: the largest relative stripe deviation judged
  Rejected,      // shear, per run: the count of rejected snapshots
};

struct ExportColumn {
  ExportColumn(std::string name_, std::string unit_, std::string description_, ColumnSource source_)
      : name(std::move(name_)), unit(std::move(unit_)), description(std::move(description_)), source(source_) {}
  std::string name;
  std::string unit;
  std::string description;
  ColumnSource source = ColumnSource::Field;
  nlohmann::json::json_pointer pointer;  // Field
  const Parameter* parameter = nullptr;  // Parameter
};

// The columns of an export of runs of `protocol`, one row per snapshot or per run; `profiles` (the query's
// stripe_profiles) adds the stripe profiles v_y_0..v_y_9 and window_v_y_0..window_v_y_9 to a per-snapshot export.
std::vector<ExportColumn> export_columns(Protocol protocol, ExportPer per, bool profiles);

}  // namespace wetgran::server
