#include "wetgran/analysis/shear_bands.h"

#include <limits>

#include "wetgran/analysis/aggregate.h"

namespace wetgran::analysis {

namespace {

constexpr double kUndefined = std::numeric_limits<double>::quiet_NaN();

// The error of an estimate from fewer than 2 runs is not defined.
double err_of(const Estimate& e) { return e.has_err() ? e.err : kUndefined; }

}  // namespace

ShearBands shear_bands(const std::vector<RunDigest>& runs, const FilterOptions& opt, bool mix_options) {
  validate(opt);
  require_filter(runs, opt, "shear_bands");

  ShearBands out;
  out.filter = opt;
  for (const PointGroup& g : group_by_point(runs)) {
    ShearBandPoint point;
    const std::vector<RunDigest> taken = choose_option_set(g.runs, mix_options, point.options);
    const std::vector<RatePoint> rates = aggregate_by_shear_rate(taken);
    const Estimate overall = band_probability(rates);
    for (const auto& p : rates) {
      point.runs_failed += p.failed;
      if (!(p.shear_rate > 0)) continue;  // no flow, no band
      point.runs += static_cast<int>(p.ok.size());
      point.accepted += p.accepted;
      point.rejected += p.rejected;
      point.by_shear_rate.push_back({p.shear_rate, p.band_probability.value, err_of(p.band_probability),
                                     static_cast<int>(p.ok.size()), p.failed, p.runs_without_accepted(), p.accepted,
                                     p.rejected});
    }
    const long snapshots = point.accepted + point.rejected;
    point.phi = g.key.phi;
    point.eps = g.key.eps;
    point.L = g.key.L;
    point.probability = overall.value;
    point.probability_err = err_of(overall);
    point.pooled_fraction = snapshots > 0 ? static_cast<double>(point.rejected) / snapshots : kUndefined;
    if (auto w = uneven_sampling_warning(rates)) point.warnings.push_back(*w);
    if (!point.options.others.empty())
      point.warnings.push_back(left_out_warning(point.options, "options.other_sets"));
    out.points.push_back(std::move(point));
  }
  return out;
}

}  // namespace wetgran::analysis
