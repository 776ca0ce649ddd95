// Handlers of GET /v1/export and GET /v1/export/columns: one tidy table of the done runs a query selects (a
// sweep, one run, or the run filters of GET /v1/runs), one row per snapshot or per run, as CSV or JSON lines, in
// the columns of export_columns.h; its metadata document (format=json-meta) and its data dictionary (docs/api.md,
// Export). The body is streamed: the header, then the rows of one run at a time, read from the store a page of
// runs at a time, so an export of thousands of runs is never held in memory; each run's snapshots are decoded a
// batch at a time (snapshot_batches.h), and the response holds a place in the pool of large responses
// (large_responses.h) until it is sent. Acceptance is the uniform-shear filter's verdict under the query's
// analysis options, by the rule GET /v1/runs/{id}/acceptance serves (analysis::snapshot_verdicts).
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/api.h"
#include "api/api_support.h"
#include "daemon/clock.h"
#include "api/export_columns.h"
#include "api/export_documents.h"
#include "api/filter_query.h"
#include "store/ingest.h"
#include "http/problem.h"
#include "http/query.h"
#include "api/run_filter_query.h"
#include "api/run_selection.h"
#include "api/snapshot_batches.h"
#include "store/store.h"
#include "wetgran/analysis.h"
#include "wetgran/parameters/analysis_options.h"
#include "wetgran/parameters/run_parameters.h"
#include "wetgran/support/provenance.h"

namespace wetgran::server {
namespace {

using nlohmann::json;

// Runs read from the store per page.
constexpr int kRunsPerPage = 50;

enum class Format { Csv, Jsonl };

// The value at `pointer`, null when absent (the first snapshot's window, a cosine run's strain).
json value_at(const json& doc, const json::json_pointer& pointer) {
  return doc.contains(pointer) ? doc.at(pointer) : json(nullptr);
}

// What an export is: its rows, format and acceptance rule, and the columns that follow (export_columns.h).
struct ExportSpec {
  RunFilter filter;
  std::optional<std::string> run;  // one run's id (run=ID)
  ExportPer per = ExportPer::Snapshot;
  Format format = Format::Csv;
  analysis::FilterOptions acceptance;
  Protocol protocol = Protocol::Shear;
  bool profiles = false;
  std::vector<ExportColumn> columns;
};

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
  ExportWriter(Store& store, ExportSpec spec)
      : store_(store), spec_(std::move(spec)), superseded_(superseded_runs(store_, spec_.filter)) {}

  bool next(std::string& out) {
    if (!header_written_) {
      header_written_ = true;
      if (spec_.format == Format::Csv) {
        std::vector<json> names;
        for (const auto& c : spec_.columns) names.push_back(c.name);
        append_row(out, names);
      }
      return true;
    }
    if (at_ == page_.size()) {
      if (done_) return false;
      page_ = spec_.run ? one_run() : store_.runs().list_runs(spec_.filter, after_seq_, kRunsPerPage);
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
    for (std::size_t i = 0; i < values.size(); ++i) line[spec_.columns[i].name] = values[i];
    out += line.dump(-1, ' ', false, json::error_handler_t::replace);
    out += '\n';
  }

  // The run asked for by id when it is done and the filters select it (as a page of at most one run).
  std::vector<RunRow> one_run() const {
    RunFilter f = spec_.filter;
    f.state = RunState::Done;
    auto row = store_.runs().get_run(*spec_.run);
    if (!row || row->state != RunState::Done) return {};
    for (auto& r : store_.runs().list_runs(f, row->seq - 1, 1))
      if (r.id == row->id) return {std::move(r)};
    return {};
  }

  // The value of column `c` of a row of `row`: `doc` is the snapshot (per snapshot) or the result (per run).
  json cell(const ExportColumn& c, const RunRow& row, const json& doc, std::size_t index,
            const analysis::SnapshotVerdict* verdict, int accepted, int rejected, bool judged) const {
    switch (c.source) {
      case ColumnSource::RunId: return row.id;
      case ColumnSource::SweepId: return sweep_of(row);
      case ColumnSource::Parent: return row.parent ? json(*row.parent) : json();
      case ColumnSource::SupersededBy: {
        const auto by = superseded_.find(row.id);
        return by == superseded_.end() ? json() : json(by->second);
      }
      case ColumnSource::Parameter:
        return row.params.contains(c.parameter->name) ? row.params[c.parameter->name] : json();
      case ColumnSource::SnapshotIndex: return index;
      case ColumnSource::Field: return value_at(doc, c.pointer);
      case ColumnSource::Judged: return verdict != nullptr;
      case ColumnSource::Accepted:
        if (spec_.per == ExportPer::Snapshot) return verdict != nullptr && verdict->accepted;
        return judged ? json(accepted) : json();
      case ColumnSource::MaxDeviation: return verdict ? json(verdict->max_deviation) : json();
      case ColumnSource::Rejected: return judged ? json(rejected) : json();
    }
    return json();
  }

  // The run's rows: its snapshots decoded, judged and written a batch at a time (snapshot_batches.h), so
  // that only the rows' text grows with the run.
  void append_run(std::string& out, const RunRow& row) const {
    auto blob = store_.blobs().result(row.id);
    if (!blob) return;  // not done any more (it cannot be: done is final); nothing to write
    const bool shear = spec_.protocol == Protocol::Shear;
    bool judged = shear;
    int accepted = 0, rejected = 0;
    std::size_t index = 0;
    const auto on_batch = [&](const json& params, json& snapshots) {
      const json input = verdict_input(params, snapshots);
      const json& batch = input.at("snapshots");
      std::vector<analysis::SnapshotVerdict> verdicts;
      if (shear) {
        try {
          verdicts = analysis::snapshot_verdicts(input, spec_.acceptance);
        } catch (const ValidationError&) {
          // The run kept no profiles (or no windows, with window=true): its snapshots are not judged.
          judged = false;
        }
        for (const auto& v : verdicts)
          if (v.judged) ++(v.accepted ? accepted : rejected);
      }
      if (spec_.per == ExportPer::Run) return;
      for (std::size_t i = 0; i < batch.size(); ++i, ++index) {
        const bool has = i < verdicts.size() && verdicts[i].judged;
        std::vector<json> values;
        for (const auto& c : spec_.columns)
          values.push_back(cell(c, row, batch[i], index, has ? &verdicts[i] : nullptr, 0, 0, false));
        append_row(out, values);
      }
    };
    const json result = decode_in_snapshot_batches(blob_text(*blob), kSnapshotBatch, on_batch);
    if (spec_.per == ExportPer::Snapshot) return;
    std::vector<json> values;
    for (const auto& c : spec_.columns) values.push_back(cell(c, row, result, 0, nullptr, accepted, rejected, judged));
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
  const std::map<std::string, std::string> superseded_;  // run id -> the continuation an analysis counts instead
  std::vector<RunRow> page_;
  std::size_t at_ = 0;
  std::int64_t after_seq_ = 0;
  bool header_written_ = false;
  bool done_ = false;
};

// The protocol of the selected done runs: the one asked for, else the one they all have (shear when there are
// none); a selection of several protocols is refused, as their columns differ.
Protocol protocol_of(Store& store, const RunFilter& filter) {
  if (filter.protocol) return *filter.protocol;
  const auto& words = run_parameter("protocol").words;
  std::vector<Protocol> present;
  for (const auto& word : words) {
    RunFilter f = filter;
    f.protocol = protocol_from_string(word);
    if (!store.runs().list_runs(f, 0, 1).empty()) present.push_back(*f.protocol);
  }
  if (present.size() > 1) {
    std::string allowed;
    for (const auto& word : words) allowed += (allowed.empty() ? "" : ", ") + word;
    throw unprocessable("the selected runs are of several protocols, whose columns differ; export one at a time",
                        "protocol", allowed);
  }
  return present.empty() ? Protocol::Shear : present.front();
}

// The export's spec from the query (docs/api.md, Export); `format` also reads json-meta.
ExportSpec export_spec(Store& store, const Query& q, bool& meta) {
  RunFilter filter = run_filter_from_query(q);
  if (filter.state && *filter.state != RunState::Done)
    throw unprocessable("only done runs have rows in an export; state=" + std::string(to_string(*filter.state)) +
                            " selects none",
                        "state", "done (or leave it out)");
  filter.state = RunState::Done;
  if (filter.sweep && !store.sweeps().get_sweep(*filter.sweep))
    throw not_found("no sweep with id '" + *filter.sweep + "'", "sweep", "the id of an existing sweep");
  ExportSpec s;
  s.run = q.text("run");
  if (s.run) {
    const auto row = store.runs().get_run(*s.run);
    if (!row) throw not_found("no run with id '" + *s.run + "'", "run", "the id of an existing run");
    if (!filter.protocol) filter.protocol = row->protocol;
  }
  s.per = q.choice("per", {"snapshot", "run"}).value_or("snapshot") == "run" ? ExportPer::Run : ExportPer::Snapshot;
  const std::string format = q.choice("format", {"csv", "jsonl", "json-meta"}).value_or("csv");
  meta = format == "json-meta";
  s.format = format == "jsonl" ? Format::Jsonl : Format::Csv;
  s.profiles = q.boolean("stripe_profiles").value_or(false);
  if (s.profiles && s.per == ExportPer::Run)
    throw unprocessable("stripe profiles are columns of snapshots; per=run has none", "stripe_profiles",
                        "false with per=run");
  s.acceptance = analysis_options_from_query(q, analysis_option_names()).filter;
  s.protocol = protocol_of(store, filter);
  s.filter = std::move(filter);
  s.columns = export_columns(s.protocol, s.per, s.profiles);
  return s;
}

// The metadata document of an export (format=json-meta): what selected the rows and decided `accepted`, and
// the data dictionary of its columns.
json export_metadata(const ExportSpec& s, const Query& q) {
  ExportMetadata m;
  for (const auto& name : run_filter_names())
    if (auto v = q.text(name.c_str())) m.selection[name] = *v;
  if (s.run) m.selection["run"] = *s.run;
  m.protocol = s.protocol;
  m.per = s.per;
  m.stripe_profiles = s.profiles;
  if (s.protocol == Protocol::Shear) m.acceptance = s.acceptance;
  m.accepted_rule =
      s.protocol == Protocol::Shear
          ? "accepted: the uniform-shear filter's verdict on the snapshot under acceptance (the rule of "
            "GET /v1/runs/{id}/acceptance); a snapshot the filter cannot judge (no profiles kept, or with "
            "window=true no window with steps) has judged=false and accepted=false"
          : std::string(to_string(s.protocol)) + " runs are not judged";
  m.superseded_rule =
      "superseded_by: the id of the longer continuation an analysis counts instead of this run; rows of "
      "superseded runs are included, leave them out to count each trajectory once";
  m.columns = column_entries(s.columns);
  m.provenance = computed_provenance(system_now());
  return document::write(m);
}

}  // namespace

HttpResponse Api::export_rows(const Query& q) const {
  bool meta = false;
  ExportSpec spec = export_spec(store_, q, meta);
  if (meta) return json_response(200, export_metadata(spec, q));
  const Format format = spec.format;
  auto writer = std::make_shared<ExportWriter>(store_, std::move(spec));
  HttpResponse r;
  r.hold = large_response_hold();  // the rows of a whole run are in memory until the client has read them
  r.content_type = format == Format::Csv ? "text/csv; charset=utf-8; header=present" : "application/x-ndjson";
  r.stream = [writer](std::string& piece) { return writer->next(piece); };
  return r;
}

HttpResponse Api::export_columns_document(const Query& q) const {
  const Parameter& p = run_parameter("protocol");
  const Protocol protocol = protocol_from_string(q.parameter(p).value_or(p.default_value).get<std::string>());
  const ExportPer per = q.choice("per", {"snapshot", "run"}).value_or("snapshot") == "run" ? ExportPer::Run
                                                                                            : ExportPer::Snapshot;
  const bool profiles = q.boolean("stripe_profiles").value_or(false) && per == ExportPer::Snapshot;
  return json_response(200, document::write(ExportColumnsAnswer{protocol, per, profiles,
                                                                column_entries(export_columns(protocol, per, profiles))}));
}

}  // namespace wetgran::server
