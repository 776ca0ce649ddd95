#include "wetgran/analysis/answers.h"

#include <nlohmann/json.hpp>

#include "analysis/document_fields.h"
#include "wetgran/units.h"
#include "wetgran/validation_error.h"

namespace wetgran::analysis {

using document::field;
using document::Null;
using nlohmann::json;

json filter_echo_json(const FilterOptions& f) { return document::write(FilterEcho{f}); }

const document::Table<PendingRuns::AtRate>& document_table(document::Tag<PendingRuns::AtRate>) {
  using R = PendingRuns::AtRate;
  using document::field;
  static const document::Table<R> t{"",
                                    "the runs not done yet at one shear rate",
                                    {field("shear_rate", &R::shear_rate, units::kShearRateUnit, "the shear rate"),
                                     field("queued", &R::queued, "", "runs queued"),
                                     field("running", &R::running, "", "runs running")}};
  return t;
}

const document::Table<PendingRuns>& document_table(document::Tag<PendingRuns>) {
  using P = PendingRuns;
  using document::field;
  static const document::Table<P> t{"PendingRuns",
                                    "runs of a point not done yet",
                                    {field("queued", &P::queued, "", "runs queued"),
                                     field("running", &P::running, "", "runs running"),
                                     field("total", &P::total, "", "queued + running"),
                                     field("per_shear_rate", &P::per_shear_rate, "", "the same by shear rate")}};
  return t;
}

json to_json(const PendingRuns& p) { return document::write(p); }

PendingRuns pending_runs_from_json(const json& j, const std::string& path) {
  return document::read<PendingRuns>(j, path);
}

namespace {

// "complete": whether no run of the point is still to come; written with "missing" (read before it).
template <class T>
document::Field<T> complete(std::function<bool(const T&)> holds_missing, std::function<bool(const T&)> none_missing) {
  return document::only_if(
      document::custom<T>(
          "complete", "whether no run is still to come (missing.total is 0)", [] { return json{{"type", "boolean"}}; },
          [none_missing](const T& a) { return json(none_missing(a)); },
          [](T&, const json& j, const std::string& path) { document::detail::boolean(j, "complete", path); }),
      holds_missing);
}

// "runs_done": the done runs the answer was made from.
template <class T>
document::Field<T> runs_done(std::optional<int> T::*member) {
  return field("runs_done", member, "", "done runs at the point", Null::Omit);
}

document::Field<FitAnswer> provenance() {
  using A = FitAnswer;
  return document::if_present(
      document::custom<A>(
          "provenance", "the program that made the cached answer and when (docs/result-format.md)",
          [] { return json{{"type", "object"}}; }, [](const A& a) { return *a.provenance; },
          [](A& a, const json& j, const std::string& path) { a.provenance = document::detail::object(j, "provenance", path); }),
      [](const A& a) { return a.provenance.has_value(); });
}

}  // namespace

const document::Table<FitAnswer>& document_table(document::Tag<FitAnswer>) {
  using A = FitAnswer;
  using document::constant;
  const auto fill = [](const A& a, Fit& f) {
    f.phi = a.phi;
    f.eps = a.eps;
    f.L = a.L;
    f.filter = a.filter;
  };
  static const document::Table<A> t{
      "Fit",
      "one point of GET /v1/fits: the Fit document (docs/analysis.md) with the point, the filter as the query gave "
      "it and the runs still to come; without a fit, error says why and sigma_a and components are null",
      {field("phi", &A::phi, "", "target phi"), field("eps", &A::eps, units::kEnergyUnit, "rupture energy"),
       field("L", &A::L, units::kLengthUnit, "box size"), document_fields::filter_echo(&A::filter),
       runs_done(&A::runs_done), field("missing", &A::missing, "", "runs of the point not done yet", Null::Omit),
       complete<A>([](const A& a) { return a.missing.has_value(); }, [](const A& a) { return a.missing->total == 0; }),
       provenance(),
       document::spread<A, Fit>(
           "fit", &A::fit, "schema_version", {"phi", "eps", "L", "filter"}, fill,
           {field("error", &A::error, "", "why there is no fit"), constant<A>("sigma_a", nullptr, "no fit"),
            constant<A>("sigma_a_err", nullptr, "no fit"), constant<A>("components", nullptr, "no fit")},
           "the Fit document's fields")}};
  return t;
}

const document::Table<FitAnswers>& document_table(document::Tag<FitAnswers>) {
  using A = FitAnswers;
  static const document::Table<A> t{
      "FitList",
      "GET /v1/fits without phi: every point of the slice",
      {field("eps", &A::eps, units::kEnergyUnit, "rupture energy"), field("L", &A::L, units::kLengthUnit, "box size"),
       document_fields::filter_echo(&A::filter), field("fits", &A::fits, "", "one answer per phi, ascending")}};
  return t;
}

const std::vector<ShearBandPoint>& ShearBandsAnswer::points() const {
  static const std::vector<ShearBandPoint> none;
  return bands ? bands->points : none;
}

namespace {

using PhiPending = std::pair<double, PendingRuns>;

// "missing" of a shear-band answer: [{phi, queued, running, total, per_shear_rate}], PendingRuns by phi.
document::Field<ShearBandsAnswer> missing_by_phi() {
  using A = ShearBandsAnswer;
  auto f = document::custom<A>(
      "missing", "runs not done yet, by phi",
      [] {
        const json phi = {{"type", "object"},
                          {"properties", {{"phi", {{"type", "number"}, {"description", "target phi"}}}}},
                          {"required", {"phi"}}};
        return json{{"type", "array"}, {"items", {{"allOf", {document::schema_or_ref<PendingRuns>(), phi}}}}};
      },
      [](const A& a) {
        json out = json::array();
        for (const auto& [phi, m] : *a.missing) {
          json e = document::write(m);
          e["phi"] = document::detail::number_json(phi);
          out.push_back(std::move(e));
        }
        return out;
      },
      [](A& a, const json& j, const std::string& path) {
        const json& list = document::detail::array(j, "missing", path);
        a.missing.emplace();
        for (std::size_t i = 0; i < list.size(); ++i) {
          const std::string where = document::detail::at(path, "missing", i);
          const json& e = document::detail::element_object(list, i, where);
          a.missing->emplace_back(document::detail::number(e, "phi", where, Null::Never),
                                  document::read<PendingRuns>(e, where));
        }
      });
  return document::if_present(f, [](const A& a) { return a.missing.has_value(); });
}

int total_missing(const ShearBandsAnswer& a) {
  int total = 0;
  for (const auto& [phi, m] : *a.missing) total += m.total;
  return total;
}

// "points" without a shear-band document: none, as no run is done yet.
document::Field<ShearBandsAnswer> no_points() {
  using A = ShearBandsAnswer;
  return document::only_if(
      document::custom<A>(
          "points", "none: no run is done yet", [] { return json{{"type", "array"}, {"maxItems", 0}}; },
          [](const A&) { return json::array(); },
          [](A&, const json& j, const std::string& path) {
            if (!document::detail::array(j, "points", path).empty())
              throw ValidationError(document::detail::join(path, "schema_version"), "is missing", "");
          }),
      [](const A& a) { return !a.error; });
}

}  // namespace

const document::Table<ShearBandsAnswer>& document_table(document::Tag<ShearBandsAnswer>) {
  using A = ShearBandsAnswer;
  static const document::Table<A> t{
      "ShearBands",
      "GET /v1/shear-bands: the shear-band document (docs/analysis.md) with the slice, the filter as the query gave "
      "it and the runs still to come per phi; without one, error says why, or points is empty when no run is done",
      {field("eps", &A::eps, units::kEnergyUnit, "rupture energy"), field("L", &A::L, units::kLengthUnit, "box size"),
       document_fields::filter_echo(&A::filter), runs_done(&A::runs_done), missing_by_phi(),
       complete<A>([](const A& a) { return a.missing.has_value(); }, [](const A& a) { return total_missing(a) == 0; }),
       document::spread<A, ShearBands>(
           "bands", &A::bands, "schema_version", {"filter"}, [](const A& a, ShearBands& b) { b.filter = a.filter; },
           {field("error", &A::error, "", "why the probabilities could not be computed"), no_points()},
           "the shear-band document's fields")}};
  return t;
}

json to_json(const FitAnswer& a) { return document::write(a); }

FitAnswer fit_answer_from_json(const json& j) { return document::read<FitAnswer>(j); }

FitAnswers fit_answers_from_json(const json& j) { return document::read<FitAnswers>(j); }

json to_json(const ShearBandsAnswer& a) { return document::write(a); }

ShearBandsAnswer shear_bands_answer_from_json(const json& j) { return document::read<ShearBandsAnswer>(j); }

}  // namespace wetgran::analysis
