#include "wetgran/analysis/fit.h"

#include <nlohmann/json.hpp>

#include "analysis/document_fields.h"
#include "wetgran/support/document.h"
#include "wetgran/units.h"

namespace wetgran::analysis {

using document::field;
using document::Null;
using nlohmann::json;

std::map<std::string, std::string> fit_units() {
  return {{"stress", "F_c/D"},
          {"shear_rate", "1/tau"},
          {"b", "F_c tau^2/D"},
          {"K", "F_c tau^n/D"},
          {"eps", "F_c D"},
          {"L", "D"},
          {"n_a", "1/D^2"},
          {"nu", "ruptures per disk per unit strain"},
          {"cpu_seconds", "s"},
          {"error_vs_cpu.coefficient", "F_c/D s^(1/2)"},
          {"probability", "fraction of snapshots"}};
}

// The tables of the fit document and its parts (wetgran/support/document.h). Units: the keys of fit_units().
namespace {

const std::string kStress = units::kStressUnit;
const std::string kRate = units::kShearRateUnit;
const std::string kNu = units::kRuptureRateUnit;
const std::string kCpu = units::kCpuTimeUnit;

}  // namespace

const document::Table<FitPoint>& document_table(document::Tag<FitPoint>) {
  using P = FitPoint;
  static const document::Table<P> t{
      "",
      "one shear rate of a component's fit",
      {field("shear_rate", &P::shear_rate, kRate, "the rate"),
       field("mean", &P::mean, kStress, "mean over the runs", Null::Allowed),
       field("stderr", &P::err, kStress, "standard error across the runs", Null::Allowed),
       field("runs", &P::runs, "", "runs averaged"),
       field("accepted", &P::accepted, "", "snapshots accepted by the filter"),
       field("rejected", &P::rejected, "", "snapshots rejected"),
       field("runs_without_accepted", &P::runs_without_accepted, "", "runs with no accepted snapshot"),
       field("residual", &P::residual, kStress, "mean - model", Null::Allowed),
       field("pull", &P::pull, "", "residual / stderr", Null::Allowed)}};
  return t;
}

const document::Table<HerschelBulkleyDoc>& document_table(document::Tag<HerschelBulkleyDoc>) {
  using H = HerschelBulkleyDoc;
  const auto fitted = [](const H& h) { return !h.error; };
  const auto num = [&](const char* name, double H::*m, std::string unit, const char* meaning) {
    return document::only_if(field(name, m, std::move(unit), meaning, Null::Allowed), fitted);
  };
  static const document::Table<H> t{
      "",
      "the Herschel-Bulkley fit a + K shear_rate^n; only model and error when it failed",
      {field("model", &H::model, "", "the model"), field("error", &H::error, "", "why the fit failed"),
       num("a", &H::a, kStress, "offset"), num("a_err", &H::a_err, kStress, "its error"),
       num("K", &H::K, units::kHerschelBulkleyKUnit, "prefactor"), num("K_err", &H::K_err, units::kHerschelBulkleyKUnit, "its error"),
       num("n", &H::n, "", "exponent"), num("n_err", &H::n_err, "", "its error"),
       num("chi2", &H::chi2, "", "chi2"), document::only_if(field("dof", &H::dof, "", "degrees of freedom"), fitted),
       num("chi2_dof", &H::chi2_dof, "", "chi2 / dof"),
       document::only_if(field("converged", &H::converged, "", "Levenberg-Marquardt converged"), fitted),
       document::only_if(field("status", &H::status, "", "its stopping reason"), fitted),
       document::only_if(field("flagged", &H::flagged, "", "a flag is raised"), fitted),
       document::only_if(field("flags", &H::flags, "", "n_below_1, negative_offset, no_degrees_of_freedom"), fitted)}};
  return t;
}

const document::Table<ComponentFit>& document_table(document::Tag<ComponentFit>) {
  using C = ComponentFit;
  static const document::Table<C> t{
      "",
      "the fit a + b shear_rate^2 of one stress component",
      {field("model", &C::model, "", "the model"), field("a", &C::a, kStress, "offset", Null::Allowed),
       field("a_err", &C::a_err, kStress, "its error", Null::Allowed),
       field("b", &C::b, units::kQuadraticCoefficientUnit, "coefficient of shear_rate^2", Null::Allowed),
       field("b_err", &C::b_err, units::kQuadraticCoefficientUnit, "its error", Null::Allowed),
       field("cov_ab", &C::cov_ab, "", "covariance of a and b", Null::Allowed),
       field("chi2", &C::chi2, "", "chi2", Null::Allowed), field("dof", &C::dof, "", "degrees of freedom"),
       field("chi2_dof", &C::chi2_dof, "", "chi2 / dof", Null::Allowed),
       field("points", &C::points, "", "the rates fitted"),
       field("herschel_bulkley", &C::herschel_bulkley, "", "the Herschel-Bulkley fit of the same points")}};
  return t;
}

const document::Table<ShearRateEntry>& document_table(document::Tag<ShearRateEntry>) {
  using R = ShearRateEntry;
  // "fitted" is written from excluded_because and checked against it on reading (it follows it in the table).
  const auto fitted = document::custom<R>(
      "fitted", "false exactly when excluded_because is given", [] { return json{{"type", "boolean"}}; },
      [](const R& r) { return json(r.fitted()); },
      [](R& r, const json& j, const std::string& path) {
        if (document::detail::boolean(j, "fitted", path) != r.fitted())
          throw ValidationError(document::detail::join(path, "fitted"),
                                "must be false exactly when excluded_because is given", "");
      });
  static const document::Table<R> t{
      "",
      "one shear rate of the point",
      {field("shear_rate", &R::shear_rate, kRate, "the rate"), field("runs_ok", &R::runs_ok, "", "ok runs"),
       field("runs_with_accepted", &R::runs_with_accepted, "", "of them, with an accepted snapshot"),
       field("runs_without_accepted", &R::runs_without_accepted, "", "without one"),
       field("runs_failed", &R::runs_failed, "", "runs not ok"),
       field("accepted", &R::accepted, "", "snapshots accepted"), field("rejected", &R::rejected, "", "snapshots rejected"),
       field("shear_band_probability", &R::shear_band_probability, "", "fraction of snapshots", Null::Allowed),
       field("shear_band_probability_err", &R::shear_band_probability_err, "", "its error", Null::Allowed),
       field("nu_measured", &R::nu_measured, kNu, "mean of summary.nu_measured", Null::Allowed),
       field("nu_measured_err", &R::nu_measured_err, kNu, "its standard error", Null::Allowed),
       field("run_ids", &R::run_ids, "", "the runs of the rate"),
       field("excluded_because", &R::excluded_because, "", "why the rate is not fitted"), fitted}};
  return t;
}

const document::Table<BootstrapDoc>& document_table(document::Tag<BootstrapDoc>) {
  using B = BootstrapDoc;
  static const document::Table<B> t{
      "",
      "the bootstrap of sigma_a",
      {field("method", &B::method, "", "how"), field("replicas", &B::replicas, "", "resamples"),
       field("seed", &B::seed, "", "its seed"), field("mean", &B::mean, kStress, "mean of the replicas", Null::Allowed),
       field("sd", &B::sd, kStress, "their standard deviation", Null::Allowed),
       field("ci68", &B::ci68, kStress, "68 % interval [lo, hi]"), field("ci95", &B::ci95, kStress, "95 % interval"),
       field("degenerate_resamples", &B::degenerate_resamples, "", "resamples that could not be fitted")}};
  return t;
}

const document::Table<ErrorVsCpuEntry>& document_table(document::Tag<ErrorVsCpuEntry>) {
  using E = ErrorVsCpuEntry;
  static const document::Table<E> t{
      "",
      "the fit on the first runs_per_rate seeds",
      {field("runs_per_rate", &E::runs_per_rate, "", "seeds per rate"), field("runs", &E::runs, "", "runs"),
       field("effective_dof", &E::effective_dof, "", "weight of the point", Null::Allowed),
       field("cpu_seconds", &E::cpu_seconds, kCpu, "CPU time of the runs", Null::Allowed),
       field("sigma_a", &E::sigma_a, kStress, "sigma_a of the fit", Null::Allowed),
       field("sigma_a_err", &E::sigma_a_err, kStress, "its error", Null::Allowed)}};
  return t;
}

const document::Table<ErrorVsCpuDoc>& document_table(document::Tag<ErrorVsCpuDoc>) {
  using E = ErrorVsCpuDoc;
  static const document::Table<E> t{
      "",
      "sigma_a_err against CPU time",
      {field("method", &E::method, "", "how"), field("points", &E::points, "", "one fit per number of seeds"),
       field("cpu_seconds_spent", &E::cpu_seconds_spent, kCpu, "CPU time of the point's runs", Null::Allowed),
       field("coefficient", &E::coefficient, "F_c/D s^(1/2)", "c of sigma_a_err = c / sqrt(cpu_seconds)",
             Null::Allowed),
       field("cpu_seconds_to_5pct", &E::cpu_seconds_to_5pct, kCpu, "projected to a 5 % error", Null::Allowed),
       field("cpu_seconds_to_1pct", &E::cpu_seconds_to_1pct, kCpu, "projected to a 1 % error", Null::Allowed),
       field("note", &E::note, "", "why a number is missing")}};
  return t;
}

const document::Table<TheoryDoc>& document_table(document::Tag<TheoryDoc>) {
  using T = TheoryDoc;
  const auto defined = [](const T& t) { return t.defined; };
  const auto sys = [&](const char* name, double T::*m, std::string unit, const char* meaning) {
    return document::only_if(field(name, m, std::move(unit), meaning, Null::Allowed), defined);
  };
  static const document::Table<T> t{
      "",
      "the theory sigma_a = n_a nu eps at the point and its comparison with the fit",
      {field("formula", &T::formula, "", "the theory"), field("B", &T::B, "", "its prefactor"),
       field("B_err", &T::B_err, "", "its error"), field("phi_rcp", &T::phi_rcp, "", "random close packing"),
       field("phi", &T::phi, "", "target phi"), field("defined", &T::defined, "", "the theory is defined here"),
       field("nu_measured_method", &T::nu_measured_method, "", "how nu_measured is made"),
       field("nu_measured", &T::nu_measured, kNu, "the measured nu at vanishing shear rate", Null::Allowed),
       field("nu_measured_err", &T::nu_measured_err, kNu, "its error", Null::Allowed),
       field("nu_measured_note", &T::nu_measured_note, "", "why nu_measured is missing"),
       document::only_if(field("nu_measured_chi2_dof", &T::nu_measured_chi2_dof, "", "chi2 / dof of its fit",
                               Null::Allowed),
                         [](const T& t) { return !t.nu_measured_note; }),
       field("reason", &T::reason, "", "why the theory is not defined"),
       field("nu", &T::nu, kNu, "the theory's nu", Null::Allowed),
       field("sigma_a_pred", &T::sigma_a_pred, kStress, "n_a nu eps", Null::Allowed),
       field("ratio_na", &T::ratio_na, "", "sigma_a / sigma_a_pred", Null::Allowed),
       field("ratio_na_err", &T::ratio_na_err, "", "its statistical error", Null::Allowed),
       field("ratio_phi", &T::ratio_phi, "", "the same at phi_actual", Null::Allowed),
       field("ratio_phi_err", &T::ratio_phi_err, "", "its statistical error", Null::Allowed),
       sys("nu_err_sys", &T::nu_err_sys, kNu, "B_err propagated"),
       sys("nu_at_phi_actual", &T::nu_at_phi_actual, kNu, "nu at phi_actual"),
       sys("sigma_a_pred_err_sys", &T::sigma_a_pred_err_sys, kStress, "B_err propagated"),
       sys("ratio_na_err_sys", &T::ratio_na_err_sys, "", "systematic error"),
       sys("ratio_na_err_total", &T::ratio_na_err_total, "", "both in quadrature"),
       sys("ratio_phi_err_sys", &T::ratio_phi_err_sys, "", "systematic error"),
       sys("ratio_phi_err_total", &T::ratio_phi_err_total, "", "both in quadrature"),
       document::only_if(field("propagated", &T::propagated, "", "which error is which"), defined)}};
  return t;
}

const document::Table<FitRunCounts>& document_table(document::Tag<FitRunCounts>) {
  using R = FitRunCounts;
  static const document::Table<R> t{
      "",
      "the runs of the point, by use",
      {field("total", &R::total, "", "runs given"), field("ok", &R::ok, "", "status ok"),
       field("failed", &R::failed, "", "not ok"), field("used", &R::used, "", "runs fitted"),
       field("without_accepted", &R::without_accepted, "", "ok runs without an accepted snapshot"),
       document::if_present(field("superseded", &R::superseded, "", "runs of other option sets left out")),
       document_fields::options(&R::options)}};
  return t;
}

const document::Table<Fit>& document_table(document::Tag<Fit>) {
  using F = Fit;
  auto components = document::custom<F>(
      "components", "the fit of each stress component: xx, xy, yx, yy",
      [] {
        json properties = json::object(), required = json::array();
        for (Component c : kComponents) {
          properties[to_string(c)] = document::json_schema<ComponentFit>();
          required.push_back(to_string(c));
        }
        return json{{"type", "object"}, {"properties", properties}, {"required", required}};
      },
      [](const F& f) {
        json out = json::object();
        for (Component c : kComponents) out[to_string(c)] = document::write(f.component(c));
        return out;
      },
      [](F& f, const json& j, const std::string& path) {
        const json& all = document::detail::object(j, "components", path);
        for (Component c : kComponents)
          f.component(c) = document::read<ComponentFit>(document::detail::object(all, to_string(c), "components"),
                                                        std::string("components.") + to_string(c));
      });
  components.children = [] { return document::nested_fields<ComponentFit>("components.xy."); };
  static const document::Table<F> t{
      "",
      "the arrest-stress fit of one point (docs/analysis.md)",
      {document::constant<F>("schema_version", kFitSchemaVersion, "version of this document's form"),
       document::constant<F>("kind", kFitKind, "the document's kind"),
       field("units", &F::units, "", "kind of number -> its unit"), field("phi", &F::phi, "", "target phi"),
       field("eps", &F::eps, units::kEnergyUnit, "rupture energy"), field("L", &F::L, units::kLengthUnit, "box size"),
       document_fields::filter(&F::filter), field("n_a", &F::n_a, units::kNumberDensityUnit, "number density", Null::Allowed),
       field("phi_actual", &F::phi_actual, "", "packing fraction of the runs", Null::Allowed),
       field("runs", &F::runs, "", "the runs, by use"),
       document::group<F>("snapshots", "snapshots of the used runs",
                          {field("accepted", &F::snapshots_accepted, "", "accepted by the filter"),
                           field("rejected", &F::snapshots_rejected, "", "rejected")}),
       document::group<F>("shear_rate_window", "the fitted rates",
                          {field("min", &F::shear_rate_min, kRate, "smallest"),
                           field("max", &F::shear_rate_max, kRate, "largest")}),
       field("run_ids", &F::run_ids, "", "the runs used"),
       document::if_present(field("engine_versions", &F::engine_versions, "", "engine versions of the runs used"),
                            [](const F& f) { return !f.engine_versions.empty(); }),
       field("shear_rates", &F::shear_rates, "", "every shear rate of the point"), components,
       field("sigma_a", &F::sigma_a, kStress, "the arrest stress: the xy offset a", Null::Allowed),
       field("sigma_a_err", &F::sigma_a_err, kStress, "its error", Null::Allowed),
       document::if_present(field("sigma_a_method", &F::sigma_a_method, "", "how sigma_a and its error are made")),
       field("sigma_a_bootstrap", &F::sigma_a_bootstrap, "", "the bootstrap of sigma_a; null when off"),
       field("theory", &F::theory, "", "the theory at the point"),
       field("shear_band_probability", &F::shear_band_probability, "", "over the fitted rates", Null::Allowed),
       field("shear_band_probability_err", &F::shear_band_probability_err, "", "its error", Null::Allowed),
       field("error_vs_cpu", &F::error_vs_cpu, "", "sigma_a_err against CPU time"),
       field("warnings", &F::warnings, "", "sentences")}};
  return t;
}

json to_json(const Fit& f) { return document::write(f); }

Fit fit_from_json(const json& j) { return document::read<Fit>(j); }

}  // namespace wetgran::analysis
