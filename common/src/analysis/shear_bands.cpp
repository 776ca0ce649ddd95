#include "wetgran/analysis/shear_bands.h"

#include <nlohmann/json.hpp>

#include "analysis/json_out.h"
#include "wetgran/analysis/aggregate.h"

namespace wetgran::analysis {

using json_out::num;
using nlohmann::json;

json shear_bands(const std::vector<RunDigest>& runs, const FilterOptions& opt) {
  validate(opt);
  require_filter(runs, opt, "shear_bands");

  json points = json::array();
  for (const PointGroup& g : group_by_point(runs)) {
    const std::vector<RatePoint> rates = aggregate_by_shear_rate(g.runs);
    const Estimate overall = band_probability(rates);
    int ok = 0, failed = 0;
    long accepted = 0, rejected = 0;
    json by_rate = json::array();
    for (const auto& p : rates) {
      failed += p.failed;
      if (!(p.shear_rate > 0)) continue;  // no flow, no band
      ok += static_cast<int>(p.ok.size());
      accepted += p.accepted;
      rejected += p.rejected;
      by_rate.push_back({{"shear_rate", p.shear_rate},
                         {"probability", num(p.band_probability.value)},
                         {"probability_err", json_out::err(p.band_probability)},
                         {"runs", p.ok.size()},
                         {"runs_failed", p.failed},
                         {"runs_without_accepted", p.runs_without_accepted()},
                         {"accepted", p.accepted},
                         {"rejected", p.rejected}});
    }
    const long snapshots = accepted + rejected;
    points.push_back(
        {{"phi", g.key.phi},
         {"eps", g.key.eps},
         {"L", g.key.L},
         {"probability", num(overall.value)},
         {"probability_err", json_out::err(overall)},
         {"pooled_fraction", snapshots > 0 ? num(static_cast<double>(rejected) / snapshots) : json(nullptr)},
         {"runs", ok},
         {"runs_failed", failed},
         {"accepted", accepted},
         {"rejected", rejected},
         {"by_shear_rate", std::move(by_rate)}});
  }
  return {
      {"schema_version", kShearBandsSchemaVersion},
      {"kind", "shear_band_probability"},
      {"filter", to_json(opt)},
      {"method", "rejected fraction of snapshots: mean over runs of each run's fraction, standard error across runs"},
      {"points", std::move(points)}};
}

}  // namespace wetgran::analysis
