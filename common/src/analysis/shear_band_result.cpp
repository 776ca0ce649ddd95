#include "wetgran/analysis/shear_band_result.h"

#include <nlohmann/json.hpp>

#include "analysis/document_fields.h"
#include "wetgran/units.h"

namespace wetgran::analysis {

using document::field;
using document::Null;
using nlohmann::json;

namespace {

const std::string kProbability = "fraction of snapshots";

}  // namespace

const document::Table<ShearBandRate>& document_table(document::Tag<ShearBandRate>) {
  using R = ShearBandRate;
  static const document::Table<R> t{
      "",
      "one shear rate of a point",
      {field("shear_rate", &R::shear_rate, units::kShearRateUnit, "the rate"),
       field("probability", &R::probability, kProbability, "mean over the runs of their rejected fraction",
             Null::Allowed),
       field("probability_err", &R::probability_err, kProbability, "its standard error across runs", Null::Allowed),
       field("runs", &R::runs, "", "ok runs"), field("runs_failed", &R::runs_failed, "", "runs not ok"),
       field("runs_without_accepted", &R::runs_without_accepted, "", "ok runs without an accepted snapshot"),
       field("accepted", &R::accepted, "", "snapshots accepted"), field("rejected", &R::rejected, "", "snapshots rejected")}};
  return t;
}

const document::Table<ShearBandPoint>& document_table(document::Tag<ShearBandPoint>) {
  using P = ShearBandPoint;
  static const document::Table<P> t{
      "",
      "one (phi, eps, L) over its ok runs at shear rates > 0",
      {field("phi", &P::phi, "", "target phi"), field("eps", &P::eps, units::kEnergyUnit, "rupture energy"),
       field("L", &P::L, units::kLengthUnit, "box size"),
       field("probability", &P::probability, kProbability, "equal-weight mean over the shear rates", Null::Allowed),
       field("probability_err", &P::probability_err, kProbability, "its error", Null::Allowed),
       field("pooled_fraction", &P::pooled_fraction, kProbability, "all rejected / all snapshots", Null::Allowed),
       field("runs", &P::runs, "", "ok runs"), field("runs_failed", &P::runs_failed, "", "runs not ok"),
       field("accepted", &P::accepted, "", "snapshots accepted"), field("rejected", &P::rejected, "", "snapshots rejected"),
       field("by_shear_rate", &P::by_shear_rate, "", "per shear rate"),
       field("warnings", &P::warnings, "", "e.g. unevenly sampled shear rates"), document_fields::options(&P::options)}};
  return t;
}

const document::Table<ShearBands>& document_table(document::Tag<ShearBands>) {
  using B = ShearBands;
  static const document::Table<B> t{
      "",
      "the shear-band probability of every point (docs/analysis.md)",
      {document::constant<B>("schema_version", kShearBandsSchemaVersion, "version of this document's form"),
       document::constant<B>("kind", kShearBandsKind, "the document's kind"), document_fields::filter(&B::filter),
       field("method", &B::method, "", "how the probabilities are made"),
       field("points", &B::points, "", "sorted by L, eps, phi")}};
  return t;
}

json to_json(const ShearBands& b) { return document::write(b); }

ShearBands shear_bands_from_json(const json& j) { return document::read<ShearBands>(j); }

}  // namespace wetgran::analysis
