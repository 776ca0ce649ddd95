#include "api/export_columns.h"

#include <algorithm>
#include <string_view>

#include "wetgran/parameters/run_parameters.h"
#include "wetgran/units.h"

namespace wetgran::server {
namespace {

using nlohmann::json;
using namespace wetgran::units;

// A measured column: the field at `path` (dots between keys) of a snapshot or of the result, for runs of the
// protocols named in `protocols` (separated by spaces; empty: every protocol), with its unit and meaning
// (docs/result-format.md).
struct FieldSpec {
  const char* path;
  const char* protocols;
  const char* unit;
  const char* description;
};

constexpr const char* kNone = "";

constexpr FieldSpec kSnapshotFields[] = {
    {"strain", "shear", kNone, "the snapshot's strain, shear_rate t"},
    {"strain", "stress", kNone, "the strain accumulated until the snapshot, the integral of the shear rate over t"},
    {"time", "", kTimeUnit, "the snapshot's time t"},
    {"shear_rate", "stress", kShearRateUnit, "the box's shear rate of the step ending at the snapshot"},
    {"stress_target", "stress", kStressUnit, "the imposed stress sigma_target(t)"},
    {"force", "cosine", kNone, "the field's force amplitude F(t), in F_c per disk"},
    {"V", "cosine", "D/tau", "flow amplitude (2/N) sum_i v_y,i cos(2 pi x_i / L)"},
    {"stress.xx", "", kStressUnit, "sigma_xx = kinetic + contact (units.h: signs)"},
    {"stress.xy", "", kStressUnit, "sigma_xy = -Pi_xy, > 0 in steady shear"},
    {"stress.yx", "", kStressUnit, "sigma_yx = -Pi_yx"},
    {"stress.yy", "", kStressUnit, "sigma_yy"},
    {"stress.kinetic.xx", "", kStressUnit, "kinetic part of sigma_xx"},
    {"stress.kinetic.xy", "", kStressUnit, "kinetic part of sigma_xy"},
    {"stress.kinetic.yx", "", kStressUnit, "kinetic part of sigma_yx"},
    {"stress.kinetic.yy", "", kStressUnit, "kinetic part of sigma_yy"},
    {"stress.contact.xx", "", kStressUnit, "contact part of sigma_xx"},
    {"stress.contact.xy", "", kStressUnit, "contact part of sigma_xy"},
    {"stress.contact.yx", "", kStressUnit, "contact part of sigma_yx"},
    {"stress.contact.yy", "", kStressUnit, "contact part of sigma_yy"},
    {"stress.capillary.xx", "", kStressUnit, "the bridges' part of the contact sigma_xx (empty when not recorded)"},
    {"stress.capillary.xy", "", kStressUnit, "the bridges' part of the contact sigma_xy (empty when not recorded)"},
    {"stress.capillary.yx", "", kStressUnit, "the bridges' part of the contact sigma_yx (empty when not recorded)"},
    {"stress.capillary.yy", "", kStressUnit, "the bridges' part of the contact sigma_yy (empty when not recorded)"},
    {"window.steps", "", kNone, "steps averaged in the window since the previous snapshot (empty: no window)"},
    {"window.stress.xx", "", kStressUnit, "sigma_xx averaged over the window"},
    {"window.stress.xy", "", kStressUnit, "sigma_xy averaged over the window"},
    {"window.stress.yx", "", kStressUnit, "sigma_yx averaged over the window"},
    {"window.stress.yy", "", kStressUnit, "sigma_yy averaged over the window"},
    {"window.V", "cosine", "D/tau", "V averaged over the window"},
    {"bridges", "", kNone, "bridges present"},
    {"ruptures", "", kNone, "cumulative ruptures since t = 0"},
    {"energy.kinetic", "", kEnergyUnit, "peculiar kinetic energy"},
    {"energy.elastic", "", kEnergyUnit, "elastic (Hertz) energy"},
    {"energy.capillary", "", kEnergyUnit, "capillary energy of the bridges"},
    {"energy.total", "", kEnergyUnit, "kinetic + elastic + capillary"},
    {"energy.work_shear", "shear stress", kEnergyUnit, "work done by the shear since t = 0"},
    {"energy.work_field", "cosine", kEnergyUnit, "work done by the field since t = 0"},
    {"energy.dissipated", "", kEnergyUnit, "eps x ruptures"},
    {"energy.residual", "", kEnergyUnit, "energy-ledger residual, zero up to integrator error"},
};

constexpr FieldSpec kRunFields[] = {
    {"status", "", kNone, "the result's status (ok: every done run)"},
    {"N", "", kNone, "disks"},
    {"N_small", "", kNone, "small disks"},
    {"N_large", "", kNone, "large disks"},
    {"phi_actual", "", kNone, "realised packing fraction"},
    {"n_a", "", kNumberDensityUnit, "areal number density N / L^2"},
    {"dt", "", kTimeUnit, "the time step used"},
    {"steps", "", kNone, "steps done"},
    {"neighbor_rebuilds", "", kNone, "neighbour-list builds"},
    {"summary.stress_mean.xx", "", kStressUnit, "mean sigma_xx over all snapshots (unfiltered)"},
    {"summary.stress_mean.xy", "", kStressUnit, "mean sigma_xy over all snapshots (unfiltered)"},
    {"summary.stress_mean.yx", "", kStressUnit, "mean sigma_yx over all snapshots (unfiltered)"},
    {"summary.stress_mean.yy", "", kStressUnit, "mean sigma_yy over all snapshots (unfiltered)"},
    {"summary.window_stress_mean.xx", "", kStressUnit, "mean window sigma_xx over the measured interval"},
    {"summary.window_stress_mean.xy", "", kStressUnit, "mean window sigma_xy over the measured interval"},
    {"summary.window_stress_mean.yx", "", kStressUnit, "mean window sigma_yx over the measured interval"},
    {"summary.window_stress_mean.yy", "", kStressUnit, "mean window sigma_yy over the measured interval"},
    {"summary.nu_measured", "shear", kRuptureRateUnit, "nu: ruptures per disk per unit strain measured"},
    {"summary.ruptures", "", kNone, "ruptures in the measured interval"},
    {"summary.bridges_mean", "", kNone, "mean bridges per disk over the snapshots"},
    {"summary.energy_balance_residual", "", kNone, "(W - eps R - dE) / W over the measured interval"},
    {"summary.energy_error_max", "", kNone, "largest relative energy-ledger error"},
    {"summary.rupture_rate", "cosine", "1/tau", "ruptures per tau in the measured interval"},
    {"summary.V_mean", "cosine", "D/tau", "time mean of V over the measured interval"},
    {"summary.nu_flow", "cosine", kNone, "ruptures per disk per unit of the mean |dv_y/dx| = 4 |V| / L"},
    {"summary.shear_rate_mean", "stress", kShearRateUnit, "mean shear rate over the measured interval"},
    {"summary.strain", "stress", kNone, "the strain accumulated at the end, the integral of the shear rate"},
    {"summary.arrest.arrested", "cosine stress", kNone, "whether the flow arrested"},
    {"summary.arrest.time", "cosine stress", kTimeUnit, "time of the arrest (empty: none)"},
    {"summary.arrest.force", "cosine", kNone, "force at the arrest, F_c per disk (empty: none)"},
    {"summary.arrest.stress", "stress", kStressUnit, "imposed stress at the arrest (empty: none)"},
    {"summary.startup.started", "stress", kNone, "whether the boundary's flow was ever sustained"},
    {"summary.startup.time", "stress", kTimeUnit, "the first time it was (empty: never)"},
    {"summary.startup.stress", "stress", kStressUnit, "imposed stress then (empty: never)"},
    {"cpu_seconds", "", kCpuTimeUnit, "CPU time of the run"},
    {"wall_seconds", "", kCpuTimeUnit, "wall-clock time of the run"},
    {"engine_version", "", kNone, "the engine version that computed the run"},
};

// The column of a field: its path less "summary.", dots as underscores; a name that is also a run parameter's
// ("strain", "time", "dt") gets `prefix` so that every column name is unique.
std::string column_name(std::string path, const std::string& prefix) {
  if (path.starts_with("summary.")) path = path.substr(8);
  for (auto& c : path)
    if (c == '.') c = '_';
  return find_parameter(run_parameters(), path) ? prefix + path : path;
}

json::json_pointer pointer_of(const std::string& path) {
  std::string pointer(1, '/');
  pointer += path;
  for (auto& c : pointer)
    if (c == '.') c = '/';
  return json::json_pointer(pointer);
}

// Whether `protocol` is one of the words of `protocols` (empty: every protocol).
bool applies(std::string_view protocols, Protocol protocol) {
  if (protocols.empty()) return true;
  const std::string_view name = to_string(protocol);
  for (std::size_t start = 0; start <= protocols.size();) {
    const std::size_t end = std::min(protocols.find(' ', start), protocols.size());
    if (protocols.substr(start, end - start) == name) return true;
    start = end + 1;
  }
  return false;
}

template <std::size_t N>
void add_fields(std::vector<ExportColumn>& out, const FieldSpec (&specs)[N], Protocol protocol,
                const std::string& prefix) {
  for (const auto& s : specs) {
    if (!applies(s.protocols, protocol)) continue;
    ExportColumn c{column_name(s.path, prefix), s.unit, s.description, ColumnSource::Field};
    c.pointer = pointer_of(s.path);
    out.push_back(std::move(c));
  }
}

void add_profiles(std::vector<ExportColumn>& out) {
  for (const char* part : {"stripes", "window"})
    for (int k = 0; k < kStripes; ++k) {
      const std::string name = std::string(part == std::string_view("stripes") ? "" : "window_") + "v_y_" +
                               std::to_string(k);
      ExportColumn c{name, "D/tau",
                     std::string(part == std::string_view("stripes") ? "centre-of-mass v_y" : "window-averaged v_y") +
                         " of stripe " + std::to_string(k) + " (lab frame; x_k = (k + 1/2) L/10)",
                     ColumnSource::Field};
      c.pointer = pointer_of(std::string(part) + ".v_y." + std::to_string(k));
      out.push_back(std::move(c));
    }
}

}  // namespace

std::vector<ExportColumn> export_columns(Protocol protocol, ExportPer per, bool profiles) {
  std::vector<ExportColumn> c = {
      {"run_id", kNone, "the run's id", ColumnSource::RunId},
      {"sweep_id", kNone, "the sweep asked for, else the run's sweeps separated by spaces (empty: none)",
       ColumnSource::SweepId},
  };
  for (const auto& p : run_parameters())
    if (belongs_to(p, protocol)) {
      ExportColumn col{p.name, p.unit, "run parameter: " + p.meaning, ColumnSource::Parameter};
      col.parameter = &p;
      c.push_back(std::move(col));
    }
  c.push_back({"parent", kNone, "the run this run extends (empty: none)", ColumnSource::Parent});
  c.push_back({"superseded_by", kNone,
               "the longer continuation of this run's trajectory that analyses count instead (empty: this run counts)",
               ColumnSource::SupersededBy});
  const bool shear = protocol == Protocol::Shear;
  if (per == ExportPer::Snapshot) {
    c.push_back({"snapshot", kNone, "0-based index of the snapshot in the result", ColumnSource::SnapshotIndex});
    add_fields(c, kSnapshotFields, protocol, "snapshot_");
    if (profiles) add_profiles(c);
    if (shear) {
      c.push_back({"judged", kNone,
                   "the filter could judge the snapshot: its profiles were kept and, with window=true, it has a "
                   "window with steps",
                   ColumnSource::Judged});
      c.push_back({"accepted", kNone,
                   "the uniform-shear filter's verdict under the export's filter, threshold and window (false when "
                   "not judged)",
                   ColumnSource::Accepted});
      c.push_back({"max_deviation", kNone, "largest relative stripe deviation judged (empty when not judged)",
                   ColumnSource::MaxDeviation});
    }
  } else {
    add_fields(c, kRunFields, protocol, "run_");
    if (shear) {
      c.push_back({"accepted", kNone, "snapshots the filter accepted", ColumnSource::Accepted});
      c.push_back({"rejected", kNone, "snapshots the filter rejected", ColumnSource::Rejected});
    }
  }
  return c;
}

}  // namespace wetgran::server
