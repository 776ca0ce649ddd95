#include "bands_report.h"

#include "csv.h"
#include "format.h"
#include "wetgran/units.h"

namespace wgclient {

namespace wa = wetgran::analysis;
using Align = Table::Align;

void print_bands_table(std::ostream& out, const wa::ShearBandsAnswer& bands) {
  namespace units = wetgran::units;
  out << "Shear-band probability at eps = " << sig(bands.eps, 6) << " " << units::kEnergyUnit
      << ", L = " << sig(bands.L, 6) << " " << units::kLengthUnit << "  (fraction of snapshots rejected by the "
      << wa::to_string(bands.filter.mode) << " filter, threshold " << sig(bands.filter.threshold, 3) << ")\n";
  if (bands.error) out << "error: " << *bands.error << "\n";
  if (!bands.points().empty()) {
    Table t({{"PHI", Align::Right},
             {with_unit("SHEAR_RATE", units::kShearRateUnit), Align::Right},
             {"PROBABILITY", Align::Right},
             {"RUNS", Align::Right},
             {"ACCEPTED", Align::Right},
             {"REJECTED", Align::Right}});
    for (const auto& p : bands.points()) {
      t.add_row({sig(p.phi, 6), "all", value_err(p.probability, p.probability_err), cell(p.runs), cell(p.accepted),
                 cell(p.rejected)});
      if (p.by_shear_rate.size() < 2) continue;
      for (const auto& r : p.by_shear_rate)
        t.add_row({"", sig(r.shear_rate, 6), value_err(r.probability, r.probability_err), cell(r.runs),
                   cell(r.accepted), cell(r.rejected)});
    }
    t.print(out);
    for (const auto& p : bands.points())
      for (const auto& w : p.warnings) out << "warning (phi " << sig(p.phi, 6) << "): " << w << "\n";
  }
  if (bands.missing)
    for (const auto& [phi, m] : *bands.missing)
      out << "phi " << sig(phi, 6) << ": " << m.running << " runs running, " << m.queued << " queued (not counted yet)\n";
}

void write_bands_csv(std::ostream& out, const wa::ShearBandsAnswer& bands) {
  write_csv_row(out,
                {"phi", "eps", "L", "shear_rate", "probability", "probability_err", "runs", "accepted", "rejected"});
  for (const auto& p : bands.points()) {
    write_csv_row(out, {cell(p.phi), cell(p.eps), cell(p.L), "", cell(p.probability), cell(p.probability_err),
                        cell(p.runs), cell(p.accepted), cell(p.rejected)});
    for (const auto& r : p.by_shear_rate)
      write_csv_row(out, {cell(p.phi), cell(p.eps), cell(p.L), cell(r.shear_rate), cell(r.probability),
                          cell(r.probability_err), cell(r.runs), cell(r.accepted), cell(r.rejected)});
  }
}

}  // namespace wgclient
