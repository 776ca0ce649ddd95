// Handler of GET /v1/export: one tidy table of the done runs a query selects (a sweep, or the run filters of
// GET /v1/runs), one row per snapshot or per run, as CSV or JSON lines (docs/api.md, Export). The body is
// streamed: the header, then the rows of one run at a time, read from the store a page of runs at a time,
// so an export of thousands of runs is never held in memory; each run's snapshots are decoded a batch at a
// time (snapshot_batches.h), and the response holds a place in the pool of large responses
// (large_responses.h) until it is sent. Acceptance is the uniform-shear filter's verdict
// under the query's analysis options, by the rule GET /v1/runs/{id}/acceptance serves
// (analysis::snapshot_verdicts).
#include <cmath>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "api.h"
#include "api_support.h"
#include "filter_query.h"
#include "ingest.h"
#include "problem.h"
#include "query.h"
#include "run_filter_query.h"
#include "snapshot_batches.h"
#include "store.h"
#include "wetgran/analysis.h"
#include "wetgran/parameters/analysis_options.h"
#include "wetgran/parameters/run_parameters.h"

namespace wetgran::server {
namespace {

using nlohmann::json;

// Runs read from the store per page.
constexpr int kRunsPerPage = 50;

enum class Per { Snapshot, Run };
enum class Format { Csv, Jsonl };

// A measured column: the field at `path` (dots between keys) of a snapshot or of the result, for runs of
// `protocol` (empty: both). The fields and their units are those of docs/result-format.md.
struct FieldSpec {
  const char* path;
  const char* protocol;
};

constexpr FieldSpec kSnapshotFields[] = {
    {"strain", "shear"},          {"time", ""},
    {"force", "cosine"},          {"V", "cosine"},
    {"stress.xx", ""},            {"stress.xy", ""},
    {"stress.yx", ""},            {"stress.yy", ""},
    {"stress.kinetic.xx", ""},    {"stress.kinetic.xy", ""},
    {"stress.kinetic.yx", ""},    {"stress.kinetic.yy", ""},
    {"stress.contact.xx", ""},    {"stress.contact.xy", ""},
    {"stress.contact.yx", ""},    {"stress.contact.yy", ""},
    {"stress.capillary.xx", ""},  {"stress.capillary.xy", ""},
    {"stress.capillary.yx", ""},  {"stress.capillary.yy", ""},
    {"window.steps", ""},         {"window.stress.xx", ""},
    {"window.stress.xy", ""},     {"window.stress.yx", ""},
    {"window.stress.yy", ""},     {"window.V", "cosine"},
    {"bridges", ""},              {"ruptures", ""},
    {"energy.kinetic", ""},       {"energy.elastic", ""},
    {"energy.capillary", ""},     {"energy.total", ""},
    {"energy.work_shear", "shear"}, {"energy.work_field", "cosine"},
    {"energy.dissipated", ""},    {"energy.residual", ""},
};

constexpr FieldSpec kRunFields[] = {
    {"status", ""},
    {"N", ""},
    {"N_small", ""},
    {"N_large", ""},
    {"phi_actual", ""},
    {"n_a", ""},
    {"dt", ""},
    {"steps", ""},
    {"neighbor_rebuilds", ""},
    {"summary.stress_mean.xx", ""},
    {"summary.stress_mean.xy", ""},
    {"summary.stress_mean.yx", ""},
    {"summary.stress_mean.yy", ""},
    {"summary.window_stress_mean.xx", ""},
    {"summary.window_stress_mean.xy", ""},
    {"summary.window_stress_mean.yx", ""},
    {"summary.window_stress_mean.yy", ""},
    {"summary.nu_measured", "shear"},
    {"summary.ruptures", ""},
    {"summary.bridges_mean", ""},
    {"summary.energy_balance_residual", ""},
    {"summary.energy_error_max", ""},
    {"summary.rupture_rate", "cosine"},
    {"summary.V_mean", "cosine"},
    {"summary.nu_flow", "cosine"},
    {"summary.arrest.arrested", "cosine"},
    {"summary.arrest.time", "cosine"},
    {"summary.arrest.force", "cosine"},
    {"cpu_seconds", ""},
    {"wall_seconds", ""},
    {"engine_version", ""},
};

struct Field {
  std::string column;
  json::json_pointer pointer;
};

// The column of a field: its path less "summary.", dots as underscores; a name that is also a run parameter's
// ("strain", "time", "dt") gets `prefix` so that every column name is unique.
std::string column_name(std::string path, const std::string& prefix) {
  if (path.starts_with("summary.")) path = path.substr(8);
  for (auto& c : path)
    if (c == '.') c = '_';
  return find_parameter(run_parameters(), path) ? prefix + path : path;
}

template <std::size_t N>
std::vector<Field> fields_of(const FieldSpec (&specs)[N], Protocol protocol, const std::string& prefix) {
  std::vector<Field> out;
  for (const auto& s : specs) {
    if (*s.protocol && std::string_view(to_string(protocol)) != s.protocol) continue;
    std::string pointer(1, '/');
    pointer += s.path;
    for (auto& c : pointer)
      if (c == '.') c = '/';
    out.push_back({column_name(s.path, prefix), json::json_pointer(pointer)});
  }
  return out;
}

// The value at `pointer`, null when absent (the first snapshot's window, a cosine run's strain).
json value_at(const json& doc, const json::json_pointer& pointer) {
  return doc.contains(pointer) ? doc.at(pointer) : json(nullptr);
}

// What an export is: its rows, format and acceptance rule, and the columns that follow from the protocol.
struct ExportSpec {
  RunFilter filter;
  Per per = Per::Snapshot;
  Format format = Format::Csv;
  analysis::FilterOptions acceptance;
  Protocol protocol = Protocol::Shear;
  std::vector<const Parameter*> parameters;  // of the protocol, in table order
  std::vector<Field> fields;                 // of a snapshot (per=snapshot) or of the result (per=run)
};

ExportSpec make_spec(RunFilter filter, Per per, Format format, const analysis::FilterOptions& acceptance,
                     Protocol protocol) {
  ExportSpec s;
  s.filter = std::move(filter);
  s.per = per;
  s.format = format;
  s.acceptance = acceptance;
  s.protocol = protocol;
  for (const auto& p : run_parameters())
    if (belongs_to(p, protocol)) s.parameters.push_back(&p);
  s.fields = per == Per::Snapshot ? fields_of(kSnapshotFields, protocol, "snapshot_")
                                  : fields_of(kRunFields, protocol, "run_");
  return s;
}

std::vector<std::string> columns_of(const ExportSpec& s) {
  std::vector<std::string> c = {"run_id", "sweep_id"};
  for (const auto* p : s.parameters) c.push_back(p->name);
  if (s.per == Per::Snapshot) c.push_back("snapshot");
  for (const auto& f : s.fields) c.push_back(f.column);
  if (s.protocol == Protocol::Shear) {
    if (s.per == Per::Snapshot) {
      c.push_back("accepted");
      c.push_back("max_deviation");
    } else {
      c.push_back("accepted");
      c.push_back("rejected");
    }
  }
  return c;
}

// A CSV cell (RFC 4180): text with a comma, quote or line break is quoted; numbers in the JSON library's
// shortest form that reads back to the same double; a non-finite number (an infinite deviation) as inf/-inf/nan;
// null as an empty cell.
void append_csv_cell(std::string& out, const json& v) {
  if (v.is_null()) return;
  if (v.is_number_float() && !std::isfinite(v.get<double>())) {
    const double x = v.get<double>();
    out += std::isnan(x) ? "nan" : x > 0 ? "inf" : "-inf";
    return;
  }
  if (!v.is_string()) {
    out += v.dump();
    return;
  }
  const std::string& text = v.get_ref<const std::string&>();
  if (text.find_first_of(",\"\r\n") == std::string::npos) {
    out += text;
    return;
  }
  out += '"';
  for (char ch : text) {
    if (ch == '"') out += '"';
    out += ch;
  }
  out += '"';
}

// Streams the export: the header, then the rows of one run per call.
class ExportWriter {
 public:
  ExportWriter(Store& store, ExportSpec spec) : store_(store), spec_(std::move(spec)), columns_(columns_of(spec_)) {}

  bool next(std::string& out) {
    if (!header_written_) {
      header_written_ = true;
      if (spec_.format == Format::Csv) {
        std::vector<json> names(columns_.begin(), columns_.end());
        append_row(out, names);
      }
      return true;
    }
    if (at_ == page_.size()) {
      if (done_) return false;
      page_ = store_.list_runs(spec_.filter, after_seq_, kRunsPerPage);
      at_ = 0;
      if (page_.size() < static_cast<std::size_t>(kRunsPerPage)) done_ = true;
      if (page_.empty()) return false;
      after_seq_ = page_.back().seq;
    }
    append_run(out, page_[at_++]);
    return true;
  }

 private:
  void append_row(std::string& out, const std::vector<json>& values) const {
    if (spec_.format == Format::Csv) {
      for (std::size_t i = 0; i < values.size(); ++i) {
        if (i) out += ',';
        append_csv_cell(out, values[i]);
      }
      out += "\r\n";
      return;
    }
    nlohmann::ordered_json line = nlohmann::ordered_json::object();
    for (std::size_t i = 0; i < values.size(); ++i) line[columns_[i]] = values[i];
    out += line.dump(-1, ' ', false, json::error_handler_t::replace);
    out += '\n';
  }

  // The run's rows: its snapshots decoded, judged and written a batch at a time (snapshot_batches.h), so
  // that only the rows' text grows with the run.
  void append_run(std::string& out, const RunRow& row) const {
    auto blob = store_.result(row.id);
    if (!blob) return;  // not done any more (it cannot be: done is final); nothing to write
    std::vector<json> lead = {row.id, sweep_of(row)};
    for (const auto* p : spec_.parameters) lead.push_back(row.params.contains(p->name) ? row.params[p->name] : json());
    const bool shear = spec_.protocol == Protocol::Shear;
    bool judged = shear;
    int accepted = 0, rejected = 0;
    std::size_t index = 0;
    const auto on_batch = [&](const json& params, json& snapshots) {
      const json input = verdict_input(params, snapshots);
      const json& batch = input.at("snapshots");
      std::vector<analysis::SnapshotVerdict> verdicts;
      bool batch_judged = false;
      if (shear) {
        try {
          verdicts = analysis::snapshot_verdicts(input, spec_.acceptance);
          batch_judged = true;
        } catch (const ValidationError&) {
          // The run kept no profiles (or no windows, with window=true): its snapshots are not judged.
          judged = false;
        }
        for (const auto& v : verdicts)
          if (v.judged) ++(v.accepted ? accepted : rejected);
      }
      if (spec_.per == Per::Run) return;
      for (std::size_t i = 0; i < batch.size(); ++i, ++index) {
        std::vector<json> values = lead;
        values.push_back(index);
        for (const auto& f : spec_.fields) values.push_back(value_at(batch[i], f.pointer));
        if (shear) {
          const bool has = batch_judged && i < verdicts.size() && verdicts[i].judged;
          values.push_back(has ? json(verdicts[i].accepted) : json());
          values.push_back(has ? json(verdicts[i].max_deviation) : json());
        }
        append_row(out, values);
      }
    };
    const json result = decode_in_snapshot_batches(blob_text(*blob), kSnapshotBatch, on_batch);
    if (spec_.per == Per::Snapshot) return;
    std::vector<json> values = lead;
    for (const auto& f : spec_.fields) values.push_back(value_at(result, f.pointer));
    if (shear) {
      values.push_back(judged ? json(accepted) : json());
      values.push_back(judged ? json(rejected) : json());
    }
    append_row(out, values);
  }

  // The sweep asked for, else the run's sweeps separated by spaces (null when it belongs to none).
  json sweep_of(const RunRow& row) const {
    if (spec_.filter.sweep) return *spec_.filter.sweep;
    if (row.sweeps.empty()) return nullptr;
    std::string ids;
    for (const auto& s : row.sweeps) ids += (ids.empty() ? "" : " ") + s;
    return ids;
  }

  Store& store_;
  const ExportSpec spec_;
  const std::vector<std::string> columns_;
  std::vector<RunRow> page_;
  std::size_t at_ = 0;
  std::int64_t after_seq_ = 0;
  bool header_written_ = false;
  bool done_ = false;
};

// The protocol of the selected done runs: the one asked for, else the one they all have (shear when there are
// none); a selection of both protocols is refused, as their columns differ.
Protocol protocol_of(Store& store, const RunFilter& filter) {
  if (filter.protocol) return *filter.protocol;
  RunFilter shear = filter, cosine = filter;
  shear.protocol = Protocol::Shear;
  cosine.protocol = Protocol::Cosine;
  const bool has_shear = !store.list_runs(shear, 0, 1).empty();
  const bool has_cosine = !store.list_runs(cosine, 0, 1).empty();
  if (has_shear && has_cosine)
    throw unprocessable("the selected runs are of both protocols, whose columns differ; export one at a time",
                        "protocol", "shear, cosine");
  return has_cosine ? Protocol::Cosine : Protocol::Shear;
}

}  // namespace

HttpResponse Api::export_rows(const Query& q) const {
  RunFilter filter = run_filter_from_query(q);
  if (filter.state && *filter.state != RunState::Done)
    throw unprocessable("only done runs have rows in an export; state=" + std::string(to_string(*filter.state)) +
                            " selects none",
                        "state", "done (or leave it out)");
  filter.state = RunState::Done;
  const Per per = q.choice("per", {"snapshot", "run"}).value_or("snapshot") == "run" ? Per::Run : Per::Snapshot;
  const Format format = q.choice("format", {"csv", "jsonl"}).value_or("csv") == "jsonl" ? Format::Jsonl : Format::Csv;
  const analysis::FilterOptions acceptance = analysis_options_from_query(q, analysis_option_names()).filter;
  if (filter.sweep && !store_.get_sweep(*filter.sweep))
    throw not_found("no sweep with id '" + *filter.sweep + "'", "sweep", "the id of an existing sweep");
  auto writer = std::make_shared<ExportWriter>(
      store_, make_spec(filter, per, format, acceptance, protocol_of(store_, filter)));
  HttpResponse r;
  r.hold = large_response_hold();  // the rows of a whole run are in memory until the client has read them
  r.content_type = format == Format::Csv ? "text/csv; charset=utf-8; header=present" : "application/x-ndjson";
  r.stream = [writer](std::string& piece) { return writer->next(piece); };
  return r;
}

}  // namespace wetgran::server
