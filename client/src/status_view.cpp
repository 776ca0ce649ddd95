#include "status_view.h"

#include <algorithm>
#include <sstream>

#include "format.h"
#include "progress_bar.h"
#include "wetgran/parameters/run_parameters.h"
#include "wetgran/parameters/protocol_presets.h"
#include "wetgran/sweep_grid.h"
#include "wetgran/units.h"

namespace wgclient {
namespace {

using Align = Table::Align;
namespace units = wetgran::units;

std::string progress_cell(const Status& s, bool bars) {
  return bars ? progress_bar(s.progress, 20) + " " + percent(s.progress) : percent(s.progress);
}

std::string eta_cell(const Status& s) { return s.finished || !s.eta ? "-" : duration(*s.eta); }
std::string cpu_cell(const Status& s) { return s.cpu ? duration(*s.cpu) : "-"; }

std::string param(const nlohmann::json& p, const char* key) {
  return p.contains(key) ? (p[key].is_number() ? sig(p[key], 6) : cell(p[key])) : "-";
}

std::string list_text(const nlohmann::json& v) {
  if (!v.is_array()) return v.is_number() ? sig(v, 6) : cell(v);
  std::string out;
  for (const auto& x : v) append_item(out, ",", x.is_number() ? sig(x, 6) : cell(x));
  return out;
}

}  // namespace

Table run_table(const std::vector<Status>& runs, bool bars) {
  Table t({{"ID"},
           {"STATE"},
           {"PROGRESS", Align::Right},
           {"ETA", Align::Right},
           {"CPU", Align::Right},
           {"PROTOCOL"},
           {"PHI", Align::Right},
           {with_unit("EPS", units::kEnergyUnit), Align::Right},
           {with_unit("RATE", units::kShearRateUnit), Align::Right},
           {with_unit("FORCE", wetgran::run_parameter("force_amplitude").unit), Align::Right},
           {with_unit("L", units::kLengthUnit), Align::Right},
           {"SEED", Align::Right},
           {"ERROR"}});
  for (const auto& s : runs)
    t.add_row({s.id, s.state, progress_cell(s, bars), eta_cell(s), cpu_cell(s), s.protocol, param(s.params, "phi"),
               param(s.params, "eps"), param(s.params, "shear_rate"), param(s.params, "force_amplitude"),
               param(s.params, "L"), param(s.params, "seed"), s.error});
  return t;
}

Table sweep_table(const std::vector<Status>& sweeps, bool bars) {
  Table t({{"SWEEP"},
           {"STATE"},
           {"PROGRESS", Align::Right},
           {"ETA", Align::Right},
           {"CPU", Align::Right},
           {"RUNS", Align::Right},
           {"DONE", Align::Right},
           {"RUNNING", Align::Right},
           {"QUEUED", Align::Right},
           {"FAILED", Align::Right},
           {"CANCELLED", Align::Right},
           {"GRID"}});
  for (const auto& s : sweeps)
    t.add_row({s.id, s.state, progress_cell(s, bars), eta_cell(s), cpu_cell(s), std::to_string(s.total),
               std::to_string(s.done), std::to_string(s.running), std::to_string(s.queued), std::to_string(s.failed),
               std::to_string(s.cancelled), grid_summary(s.params)});
  return t;
}

std::string status_tables(const std::vector<Status>& all, bool bars) {
  std::vector<Status> runs, sweeps;
  for (const auto& s : all) (s.sweep ? sweeps : runs).push_back(s);
  std::string out;
  if (!runs.empty()) out += run_table(runs, bars).str();
  if (!sweeps.empty()) append_item(out, "\n", sweep_table(sweeps, bars).str());
  return out;
}

std::string progress_line(const Status& s, int width) {
  std::ostringstream o;
  o << (s.sweep ? "sweep " : "run ") << s.id << "  ";
  const int bar = std::clamp(width - 70, 10, 40);
  o << progress_bar(s.progress, bar) << " " << percent(s.progress) << "  ";
  if (s.sweep) {
    o << s.done << "/" << s.total << " done";
    if (s.running) o << ", " << s.running << " running";
    if (s.queued) o << ", " << s.queued << " queued";
    if (s.failed) o << ", " << s.failed << " failed";
    if (s.cancelled) o << ", " << s.cancelled << " cancelled";
  } else {
    o << s.state;
  }
  if (!s.finished && s.eta) o << "  ETA " << duration(*s.eta);
  return o.str();
}

std::string final_line(const Status& s) {
  std::ostringstream o;
  if (s.sweep) {
    o << "sweep " << s.id << ": " << s.done << " of " << s.total << " runs done";
    if (s.failed) o << ", " << s.failed << " failed";
    if (s.cancelled) o << ", " << s.cancelled << " cancelled";
  } else {
    o << "run " << s.id << ": " << s.state;
    if (!s.error.empty()) o << " (" << s.error << ")";
  }
  if (s.cpu) o << ", " << duration(*s.cpu) << " CPU";
  return o.str();
}

std::string grid_summary(const nlohmann::json& r) {
  std::string out;
  std::vector<std::string> keys = {"protocol"};
  for (const auto& g : wetgran::sweep_grid_parameters_all()) keys.push_back(g);
  keys.push_back("seeds");
  keys.push_back(wetgran::kPresetParameter);
  for (const auto& k : keys)
    if (r.contains(k)) append_item(out, " ", k + "=" + list_text(r[k]));
  return out;
}

}  // namespace wgclient
