#include "wetgran/report/fit_report.h"

#include "wetgran/report/format.h"
#include "wetgran/report/paper_reference.h"
#include "wetgran/report/table.h"
#include "wetgran/units.h"

namespace wetgran::report {

const nlohmann::json& member(const nlohmann::json& j, const char* key) {
  static const nlohmann::json null;
  if (!j.is_object()) return null;
  auto it = j.find(key);
  return it == j.end() ? null : *it;
}

namespace {

using json = nlohmann::json;
using Align = Table::Align;
namespace u = wetgran::units;

const json& get(const json& j, const char* key) { return member(j, key); }

bool flag(const json& j, const char* key) {
  const json& v = get(j, key);
  return v.is_boolean() && v.get<bool>();
}

double num(const json& j, const char* key, double fallback = 0) {
  const json& v = get(j, key);
  return v.is_number() ? v.get<double>() : fallback;
}

int count(const json& j, const char* key) { return static_cast<int>(num(j, key)); }

// "0.094 ± 0.004 F_c/D"; a missing value ("-") has no unit.
std::string quantity(const std::string& text, const char* unit) { return text == "-" ? text : text + " " + unit; }

std::string missing_text(const json& fit) {
  const json& m = get(fit, "missing");
  const int q = count(m, "queued"), r = count(m, "running");
  if (q + r == 0) return "";
  return std::to_string(r) + " running, " + std::to_string(q) + " queued";
}

// "phi = 0.78, eps = 0.05, L = 20  (filter amplitude, threshold 0.3, window averages)"
std::string point_line(const json& fit) {
  std::string line = "phi = " + sig(get(fit, "phi"), 6) + ", eps = " + sig(get(fit, "eps"), 6) + " " + u::kEnergyUnit +
                     ", L = " + sig(get(fit, "L"), 6) + " " + u::kLengthUnit;
  const json& filter = get(fit, "filter");
  if (filter.is_object())
    line += "  (filter " + cell(get(filter, "mode")) + ", threshold " + sig(get(filter, "threshold"), 3) +
            (flag(filter, "window") || cell(get(filter, "profiles")) == "window" ? ", window averages" : "") + ")";
  return line;
}

void print_counts(std::ostream& out, const json& fit, const FitReportExtras& extras) {
  const json& runs = get(fit, "runs");
  const json& snaps = get(fit, "snapshots");
  out << "runs: " << count(runs, "used") << " used of " << count(runs, "total") + extras.failed + extras.cancelled
      << " (" << count(runs, "failed") + extras.failed << " failed, " << extras.cancelled << " cancelled, "
      << count(runs, "without_accepted") << " without accepted snapshots); snapshots: " << count(snaps, "accepted")
      << " accepted, " << count(snaps, "rejected") << " rejected";
  if (auto m = missing_text(fit); !m.empty()) out << "; still to come: " << m;
  out << "\n";
}

void print_components(std::ostream& out, const json& fit) {
  const auto ref = paper_reference(num(fit, "phi"), num(fit, "eps"), num(fit, "L"));
  std::vector<Table::Column> cols = {{"COMPONENT"},
                                     {with_unit("a = sigma(0)", u::kStressUnit), Align::Right},
                                     {with_unit("b", u::kQuadraticCoefficientUnit), Align::Right},
                                     {"CHI2/DOF", Align::Right}};
  if (ref) cols.push_back({"PAPER a + b gd^2"});
  Table t(cols);
  for (const char* c : {"xy", "yx", "xx", "yy"}) {
    const json& comp = get(get(fit, "components"), c);
    if (comp.is_null()) continue;
    std::vector<std::string> row = {std::string("sigma_") + c, value_err(get(comp, "a"), get(comp, "a_err")),
                                    value_err(get(comp, "b"), get(comp, "b_err")), sig(get(comp, "chi2_dof"), 3)};
    if (ref) {
      const auto p = paper_component(*ref, c);
      row.push_back(p ? sig(p->a, 3) + " + " + sig(p->b, 3) + " gd^2" : "");
    }
    t.add_row(row);
  }
  t.print(out);
}

void print_sigma_a(std::ostream& out, const json& fit) {
  out << "sigma_a = a_xy = " << quantity(value_err(get(fit, "sigma_a"), get(fit, "sigma_a_err")), u::kStressUnit);
  if (auto ref = paper_reference(num(fit, "phi"), num(fit, "eps"), num(fit, "L")))
    out << "   (paper: " << sig(ref->xy.a, 3)
        << "; theory n_a nu eps = " << sig(get(get(fit, "theory"), "sigma_a_pred"), 3) << ", paper's "
        << sig(ref->sigma_a_pred, 3) << ")";
  out << "\n";
  const json& boot = get(fit, "sigma_a_bootstrap");
  if (boot.is_object() && get(boot, "ci68").is_array() && get(boot, "ci68").size() == 2)
    out << "  bootstrap over runs: sd " << sig(get(boot, "sd"), 2) << ", 68% interval [" << sig(get(boot, "ci68")[0], 3)
        << ", " << sig(get(boot, "ci68")[1], 3) << "] " << u::kStressUnit << "\n";
  const json& hb = get(get(get(fit, "components"), "xy"), "herschel_bulkley");
  if (hb.is_object() && !get(hb, "error").is_string()) {
    out << "  Herschel-Bulkley a + K gd^n: a = " << value_err(get(hb, "a"), get(hb, "a_err")) << " " << u::kStressUnit
        << ", K = " << value_err(get(hb, "K"), get(hb, "K_err")) << " " << u::kHerschelBulkleyKUnit
        << ", n = " << value_err(get(hb, "n"), get(hb, "n_err"));
    if (flag(hb, "flagged")) {
      std::string flags;
      for (const auto& f : get(hb, "flags")) append_item(flags, ", ", cell(f));
      out << "  [flagged: " << flags << "]";
    }
    out << "\n";
  }
}

void print_theory(std::ostream& out, const json& fit) {
  const json& th = get(fit, "theory");
  if (th.is_null()) return;
  out << "Theory: " << cell(get(th, "formula")) << ", B = " << value_err(get(th, "B"), get(th, "B_err"))
      << ", phi_rcp = " << sig(get(th, "phi_rcp"), 3) << "\n";
  out << "  nu measured  = "
      << quantity(value_err(get(th, "nu_measured"), get(th, "nu_measured_err")), u::kRuptureRateUnit) << "\n";
  if (!flag(th, "defined")) {
    out << "  theory not defined here: " << cell(get(th, "reason")) << "\n";
    return;
  }
  out << "  nu theory    = " << quantity(value_err(get(th, "nu"), get(th, "nu_err_sys")), u::kRuptureRateUnit)
      << " (± from B)\n";
  out << "  n_a nu eps   = "
      << quantity(value_err(get(th, "sigma_a_pred"), get(th, "sigma_a_pred_err_sys")), u::kStressUnit)
      << "  (n_a = " << quantity(sig(get(fit, "n_a"), 4), u::kNumberDensityUnit) << ")\n";
  out << "  sigma_a / (n_a nu eps) = " << value_err(get(th, "ratio_na"), get(th, "ratio_na_err")) << " (stat) ± "
      << sig(get(th, "ratio_na_err_sys"), 2) << " (B)\n";
  out << "  sigma_a / (phi nu eps) = " << value_err(get(th, "ratio_phi"), get(th, "ratio_phi_err")) << " (stat) ± "
      << sig(get(th, "ratio_phi_err_sys"), 2) << " (B)\n";
}

void print_points(std::ostream& out, const json& fit) {
  const json& xy = get(get(fit, "components"), "xy");
  Table t({{with_unit("SHEAR_RATE", u::kShearRateUnit), Align::Right},
           {with_unit("sigma_xy", u::kStressUnit), Align::Right},
           {"RUNS", Align::Right},
           {"ACCEPTED", Align::Right},
           {"REJECTED", Align::Right},
           {"PULL", Align::Right}});
  for (const auto& p : get(xy, "points"))
    t.add_row({sig(get(p, "shear_rate"), 6), value_err(get(p, "mean"), get(p, "stderr")), cell(get(p, "runs")),
               cell(get(p, "accepted")), cell(get(p, "rejected")), sig(get(p, "pull"), 2)});
  out << "Points of the fit (mean over runs ± standard error across runs):\n";
  t.print(out);
  for (const auto& r : get(fit, "shear_rates"))
    if (get(r, "excluded_because").is_string())
      out << "  shear rate " << sig(get(r, "shear_rate"), 6) << " " << u::kShearRateUnit
          << " not fitted: " << cell(get(r, "excluded_because")) << "\n";
}

void print_cost(std::ostream& out, const json& fit) {
  const json& e = get(fit, "error_vs_cpu");
  if (e.is_null()) return;
  out << "Error against CPU time (fits on the first k seeds per shear rate):\n";
  Table t({{"SEEDS/RATE", Align::Right},
           {"RUNS", Align::Right},
           {"CPU", Align::Right},
           {with_unit("sigma_a", u::kStressUnit), Align::Right}});
  for (const auto& p : get(e, "points"))
    t.add_row({cell(get(p, "runs_per_rate")), cell(get(p, "runs")), duration(get(p, "cpu_seconds")),
               value_err(get(p, "sigma_a"), get(p, "sigma_a_err"))});
  t.print(out);
  out << "  spent " << duration(get(e, "cpu_seconds_spent"))
      << " CPU; sigma_a to 5%: " << duration(get(e, "cpu_seconds_to_5pct"))
      << " CPU in total, to 1%: " << duration(get(e, "cpu_seconds_to_1pct")) << "\n";
  if (get(e, "note").is_string()) out << "  note: " << cell(get(e, "note")) << "\n";
}

}  // namespace

void print_fit_table(std::ostream& out, const json& fit, const FitReportExtras& extras) {
  out << "Arrest-stress fit at " << point_line(fit) << "\n";
  if (get(fit, "error").is_string()) {
    out << "no fit: " << cell(get(fit, "error")) << "\n";
    if (!extras.no_fit_hint.empty()) out << "  " << extras.no_fit_hint << "\n";
    if (extras.failed + extras.cancelled > 0)
      out << "runs that ended without a result: " << extras.failed << " failed, " << extras.cancelled << " cancelled\n";
    if (auto m = missing_text(fit); !m.empty()) out << "runs still to come at this point: " << m << "\n";
    return;
  }
  print_counts(out, fit, extras);
  out << "\n";
  print_components(out, fit);
  out << "\n";
  print_sigma_a(out, fit);
  out << "\n";
  print_theory(out, fit);
  out << "\n";
  print_points(out, fit);
  out << "shear-band probability: "
      << value_err(get(fit, "shear_band_probability"), get(fit, "shear_band_probability_err"))
      << " (fraction of snapshots rejected)\n\n";
  print_cost(out, fit);
  const json& warnings = get(fit, "warnings");
  if (warnings.is_array() && !warnings.empty()) {
    out << "\nwarnings:\n";
    for (const auto& w : warnings) out << "  - " << cell(w) << "\n";
  }
}

void print_fit_summary(std::ostream& out, const json& fits, const std::map<double, FitReportExtras>& extras) {
  out << "Arrest-stress fits at eps = " << sig(get(fits, "eps"), 6) << " " << u::kEnergyUnit
      << ", L = " << sig(get(fits, "L"), 6) << " " << u::kLengthUnit << "\n";
  Table t({{"PHI", Align::Right},
           {with_unit("sigma_a", u::kStressUnit), Align::Right},
           {with_unit("n_a nu eps", u::kStressUnit), Align::Right},
           {"RATIO_NA", Align::Right},
           {"RATIO_PHI", Align::Right},
           {"BANDS", Align::Right},
           {"DONE", Align::Right},
           {"FAILED", Align::Right},
           {"CANCELLED", Align::Right},
           {"NOTE"}});
  for (const auto& f : get(fits, "fits")) {
    const json& th = get(f, "theory");
    const auto it = extras.find(num(f, "phi"));
    const FitReportExtras e = it == extras.end() ? FitReportExtras{} : it->second;
    std::string note = get(f, "error").is_string() ? cell(get(f, "error")) : "";
    if (auto m = missing_text(f); !m.empty()) note = (note.empty() ? "" : note + "; ") + m;
    if (note.size() > 60) note = note.substr(0, 57) + "...";
    t.add_row({sig(get(f, "phi"), 6), value_err(get(f, "sigma_a"), get(f, "sigma_a_err")),
               sig(get(th, "sigma_a_pred"), 3), value_err(get(th, "ratio_na"), get(th, "ratio_na_err")),
               value_err(get(th, "ratio_phi"), get(th, "ratio_phi_err")),
               value_err(get(f, "shear_band_probability"), get(f, "shear_band_probability_err")),
               cell(get(f, "runs_done")), std::to_string(count(get(f, "runs"), "failed") + e.failed),
               std::to_string(e.cancelled), note});
  }
  t.print(out);
}

}  // namespace wetgran::report
