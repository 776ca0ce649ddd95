#include "wetgran/report/fit_report.h"

#include "wetgran/report/format.h"
#include "wetgran/report/paper_reference.h"
#include "wetgran/report/table.h"
#include "wetgran/units.h"

namespace wetgran::report {

namespace {

using analysis::Component;
using analysis::Fit;
using analysis::FitAnswer;
using Align = Table::Align;
namespace u = wetgran::units;

// "0.094 ± 0.004 F_c/D"; a missing value ("-") has no unit.
std::string quantity(const std::string& text, const char* unit) { return text == "-" ? text : text + " " + unit; }

std::string missing_text(const FitAnswer& a) {
  if (!a.missing || a.missing->queued + a.missing->running == 0) return "";
  return std::to_string(a.missing->running) + " running, " + std::to_string(a.missing->queued) + " queued";
}

// "phi = 0.78, eps = 0.05, L = 20  (filter amplitude, threshold 0.3, window averages)"
std::string point_line(const FitAnswer& a) {
  return "phi = " + sig(a.phi, 6) + ", eps = " + sig(a.eps, 6) + " " + u::kEnergyUnit + ", L = " + sig(a.L, 6) + " " +
         u::kLengthUnit + "  (filter " + analysis::to_string(a.filter.mode) + ", threshold " +
         sig(a.filter.threshold, 3) + (a.filter.use_window ? ", window averages" : "") + ")";
}

void print_counts(std::ostream& out, const FitAnswer& a, const FitReportExtras& extras) {
  const Fit& fit = *a.fit;
  out << "runs: " << fit.runs.used << " used of " << fit.runs.total + extras.failed + extras.cancelled << " ("
      << fit.runs.failed + extras.failed << " failed, " << extras.cancelled << " cancelled, "
      << fit.runs.without_accepted << " without accepted snapshots); snapshots: " << fit.snapshots_accepted
      << " accepted, " << fit.snapshots_rejected << " rejected";
  if (auto m = missing_text(a); !m.empty()) out << "; still to come: " << m;
  out << "\n";
}

void print_components(std::ostream& out, const Fit& fit) {
  const auto ref = paper_reference(fit.phi, fit.eps, fit.L);
  std::vector<Table::Column> cols = {{"COMPONENT"},
                                     {with_unit("a = sigma(0)", u::kStressUnit), Align::Right},
                                     {with_unit("b", u::kQuadraticCoefficientUnit), Align::Right},
                                     {"CHI2/DOF", Align::Right}};
  if (ref) cols.push_back({"PAPER a + b gd^2"});
  Table t(cols);
  for (Component c : {Component::xy, Component::yx, Component::xx, Component::yy}) {
    const analysis::ComponentFit& comp = fit.component(c);
    const std::string name = analysis::to_string(c);
    std::vector<std::string> row = {"sigma_" + name, value_err(comp.a, comp.a_err), value_err(comp.b, comp.b_err),
                                    sig(comp.chi2_dof, 3)};
    if (ref) {
      const auto p = paper_component(*ref, name);
      row.push_back(p ? sig(p->a, 3) + " + " + sig(p->b, 3) + " gd^2" : "");
    }
    t.add_row(row);
  }
  t.print(out);
}

void print_sigma_a(std::ostream& out, const Fit& fit) {
  out << "sigma_a = a_xy = " << quantity(value_err(fit.sigma_a, fit.sigma_a_err), u::kStressUnit);
  if (auto ref = paper_reference(fit.phi, fit.eps, fit.L))
    out << "   (paper: " << sig(ref->xy.a, 3) << "; theory n_a nu eps = " << sig(fit.theory.sigma_a_pred, 3)
        << ", paper's " << sig(ref->sigma_a_pred, 3) << ")";
  out << "\n";
  if (const auto& boot = fit.sigma_a_bootstrap)
    out << "  bootstrap over runs: sd " << sig(boot->sd, 2) << ", 68% interval [" << sig(boot->ci68[0], 3) << ", "
        << sig(boot->ci68[1], 3) << "] " << u::kStressUnit << "\n";
  const analysis::HerschelBulkleyDoc& hb = fit.component(Component::xy).herschel_bulkley;
  if (!hb.error) {
    out << "  Herschel-Bulkley a + K gd^n: a = " << value_err(hb.a, hb.a_err) << " " << u::kStressUnit
        << ", K = " << value_err(hb.K, hb.K_err) << " " << u::kHerschelBulkleyKUnit
        << ", n = " << value_err(hb.n, hb.n_err);
    if (hb.flagged) {
      std::string flags;
      for (const auto& f : hb.flags) append_item(flags, ", ", f);
      out << "  [flagged: " << flags << "]";
    }
    out << "\n";
  }
}

void print_theory(std::ostream& out, const Fit& fit) {
  const analysis::TheoryDoc& th = fit.theory;
  out << "Theory: " << th.formula << ", B = " << value_err(th.B, th.B_err) << ", phi_rcp = " << sig(th.phi_rcp, 3)
      << "\n";
  out << "  nu measured  = " << quantity(value_err(th.nu_measured, th.nu_measured_err), u::kRuptureRateUnit) << "\n";
  if (!th.defined) {
    out << "  theory not defined here: " << th.reason.value_or("") << "\n";
    return;
  }
  out << "  nu theory    = " << quantity(value_err(th.nu, th.nu_err_sys), u::kRuptureRateUnit) << " (± from B)\n";
  out << "  n_a nu eps   = " << quantity(value_err(th.sigma_a_pred, th.sigma_a_pred_err_sys), u::kStressUnit)
      << "  (n_a = " << quantity(sig(fit.n_a, 4), u::kNumberDensityUnit) << ")\n";
  out << "  sigma_a / (n_a nu eps) = " << value_err(th.ratio_na, th.ratio_na_err) << " (stat) ± "
      << sig(th.ratio_na_err_sys, 2) << " (B)\n";
  out << "  sigma_a / (phi nu eps) = " << value_err(th.ratio_phi, th.ratio_phi_err) << " (stat) ± "
      << sig(th.ratio_phi_err_sys, 2) << " (B)\n";
}

void print_points(std::ostream& out, const Fit& fit) {
  Table t({{with_unit("SHEAR_RATE", u::kShearRateUnit), Align::Right},
           {with_unit("sigma_xy", u::kStressUnit), Align::Right},
           {"RUNS", Align::Right},
           {"ACCEPTED", Align::Right},
           {"REJECTED", Align::Right},
           {"PULL", Align::Right}});
  for (const auto& p : fit.component(Component::xy).points)
    t.add_row({sig(p.shear_rate, 6), value_err(p.mean, p.err), cell(p.runs), cell(p.accepted), cell(p.rejected),
               sig(p.pull, 2)});
  out << "Points of the fit (mean over runs ± standard error across runs):\n";
  t.print(out);
  for (const auto& r : fit.shear_rates)
    if (r.excluded_because)
      out << "  shear rate " << sig(r.shear_rate, 6) << " " << u::kShearRateUnit << " not fitted: " << *r.excluded_because
          << "\n";
}

void print_cost(std::ostream& out, const Fit& fit) {
  const analysis::ErrorVsCpuDoc& e = fit.error_vs_cpu;
  out << "Error against CPU time (fits on the first k seeds per shear rate):\n";
  Table t({{"SEEDS/RATE", Align::Right},
           {"RUNS", Align::Right},
           {"CPU", Align::Right},
           {with_unit("sigma_a", u::kStressUnit), Align::Right}});
  for (const auto& p : e.points)
    t.add_row({cell(p.runs_per_rate), cell(p.runs), duration(p.cpu_seconds), value_err(p.sigma_a, p.sigma_a_err)});
  t.print(out);
  out << "  spent " << duration(e.cpu_seconds_spent) << " CPU; sigma_a to 5%: " << duration(e.cpu_seconds_to_5pct)
      << " CPU in total, to 1%: " << duration(e.cpu_seconds_to_1pct) << "\n";
  if (e.note) out << "  note: " << *e.note << "\n";
}

}  // namespace

void print_fit_table(std::ostream& out, const FitAnswer& a, const FitReportExtras& extras) {
  out << "Arrest-stress fit at " << point_line(a) << "\n";
  if (!a.fit) {
    out << "no fit: " << a.error << "\n";
    if (!extras.no_fit_hint.empty()) out << "  " << extras.no_fit_hint << "\n";
    if (extras.failed + extras.cancelled > 0)
      out << "runs that ended without a result: " << extras.failed << " failed, " << extras.cancelled << " cancelled\n";
    if (auto m = missing_text(a); !m.empty()) out << "runs still to come at this point: " << m << "\n";
    return;
  }
  const Fit& fit = *a.fit;
  print_counts(out, a, extras);
  out << "\n";
  print_components(out, fit);
  out << "\n";
  print_sigma_a(out, fit);
  out << "\n";
  print_theory(out, fit);
  out << "\n";
  print_points(out, fit);
  out << "shear-band probability: " << value_err(fit.shear_band_probability, fit.shear_band_probability_err)
      << " (fraction of snapshots rejected)\n\n";
  print_cost(out, fit);
  if (!fit.warnings.empty()) {
    out << "\nwarnings:\n";
    for (const auto& w : fit.warnings) out << "  - " << w << "\n";
  }
}

void print_fit_summary(std::ostream& out, const analysis::FitAnswers& fits,
                       const std::map<double, FitReportExtras>& extras) {
  out << "Arrest-stress fits at eps = " << sig(fits.eps, 6) << " " << u::kEnergyUnit << ", L = " << sig(fits.L, 6)
      << " " << u::kLengthUnit << "\n";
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
  for (const FitAnswer& a : fits.fits) {
    const auto it = extras.find(a.phi);
    const FitReportExtras e = it == extras.end() ? FitReportExtras{} : it->second;
    std::string note = a.fit ? "" : a.error;
    if (auto m = missing_text(a); !m.empty()) note = (note.empty() ? "" : note + "; ") + m;
    if (note.size() > 60) note = note.substr(0, 57) + "...";
    std::vector<std::string> row = {sig(a.phi, 6), "-", "-", "-", "-", "-"};
    if (a.fit) {
      const Fit& f = *a.fit;
      row = {sig(a.phi, 6),
             value_err(f.sigma_a, f.sigma_a_err),
             sig(f.theory.sigma_a_pred, 3),
             value_err(f.theory.ratio_na, f.theory.ratio_na_err),
             value_err(f.theory.ratio_phi, f.theory.ratio_phi_err),
             value_err(f.shear_band_probability, f.shear_band_probability_err)};
    }
    row.push_back(a.runs_done ? cell(*a.runs_done) : "");
    row.push_back(std::to_string((a.fit ? a.fit->runs.failed : 0) + e.failed));
    row.push_back(std::to_string(e.cancelled));
    row.push_back(note);
    t.add_row(row);
  }
  t.print(out);
}

}  // namespace wetgran::report
