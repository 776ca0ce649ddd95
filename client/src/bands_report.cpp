#include "bands_report.h"

#include "csv.h"
#include "format.h"
#include "wetgran/units.h"

namespace wgclient {
namespace {

using json = nlohmann::json;
using Align = Table::Align;

json field(const json& j, const char* key) { return j.is_object() && j.contains(key) ? j[key] : json(); }

}  // namespace

json bands_points(const json& bands) {
  const json p = field(bands, "points");
  return p.is_array() ? p : json::array();
}

void print_bands_table(std::ostream& out, const json& bands) {
  const json filter = field(bands, "filter");
  namespace units = wetgran::units;
  out << "Shear-band probability at eps = " << sig(field(bands, "eps"), 6) << " " << units::kEnergyUnit
      << ", L = " << sig(field(bands, "L"), 6) << " " << units::kLengthUnit
      << "  (fraction of snapshots rejected by the " << cell(field(filter, "mode")) << " filter, threshold "
      << sig(field(filter, "threshold"), 3) << ")\n";
  if (field(bands, "error").is_string()) out << "error: " << cell(field(bands, "error")) << "\n";
  const json points = bands_points(bands);
  if (!points.empty()) {
    Table t({{"PHI", Align::Right},
             {with_unit("SHEAR_RATE", units::kShearRateUnit), Align::Right},
             {"PROBABILITY", Align::Right},
             {"RUNS", Align::Right},
             {"ACCEPTED", Align::Right},
             {"REJECTED", Align::Right}});
    for (const auto& p : points) {
      t.add_row({sig(field(p, "phi"), 6), "all", value_err(field(p, "probability"), field(p, "probability_err")),
                 cell(field(p, "runs")), cell(field(p, "accepted")), cell(field(p, "rejected"))});
      const json by_rate = field(p, "by_shear_rate");
      if (!by_rate.is_array() || by_rate.size() < 2) continue;
      for (const auto& r : by_rate)
        t.add_row({"", sig(field(r, "shear_rate"), 6), value_err(field(r, "probability"), field(r, "probability_err")),
                   cell(field(r, "runs")), cell(field(r, "accepted")), cell(field(r, "rejected"))});
    }
    t.print(out);
  }
  const json missing = field(bands, "missing");
  if (missing.is_array())
    for (const auto& m : missing)
      out << "phi " << sig(field(m, "phi"), 6) << ": " << cell(field(m, "running")) << " runs running, "
          << cell(field(m, "queued")) << " queued (not counted yet)\n";
}

void write_bands_csv(std::ostream& out, const json& bands) {
  write_csv_row(out,
                {"phi", "eps", "L", "shear_rate", "probability", "probability_err", "runs", "accepted", "rejected"});
  for (const auto& p : bands_points(bands)) {
    const auto row = [&](const json& r, const std::string& rate) {
      write_csv_row(out, {cell(field(p, "phi")), cell(field(p, "eps")), cell(field(p, "L")), rate,
                          cell(field(r, "probability")), cell(field(r, "probability_err")), cell(field(r, "runs")),
                          cell(field(r, "accepted")), cell(field(r, "rejected"))});
    };
    row(p, "");
    const json by_rate = field(p, "by_shear_rate");
    if (by_rate.is_array())
      for (const auto& r : by_rate) row(r, cell(field(r, "shear_rate")));
  }
}

}  // namespace wgclient
