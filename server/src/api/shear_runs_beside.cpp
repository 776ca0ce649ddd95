#include "api/shear_runs_beside.h"

#include <nlohmann/json.hpp>

#include "api/run_selection.h"
#include "wetgran/analysis/arrest_fit.h"
#include "wetgran/parameters/run_parameters.h"

namespace wetgran::server {

std::vector<analysis::RunDigest> shear_digests_beside(Store& store, const analysis::PointKey& key,
                                                      const RunFilter& other) {
  const analysis::FitOptions opt;
  const int variant = digest_variant(opt.filter.mode == analysis::FilterMode::Amplitude, opt.filter.use_window);
  RunFilter shear;
  shear.protocol = Protocol::Shear;
  shear.phi = key.phi;
  shear.eps = key.eps;
  shear.L = key.L;
  for (const auto& [name, value] : other.params)
    if (belongs_to(run_parameter(name), Protocol::Shear)) shear.params.emplace_back(name, value);
  const SelectedRuns selected = select_done_runs(store, shear);
  std::vector<analysis::RunDigest> runs;
  for (const auto& row : store.digest_rows().digests(variant, key.eps, key.L, key.phi))
    if (selected.ids.count(row.run_id)) runs.push_back(analysis::digest_from_json(nlohmann::json::parse(row.json)));
  return runs;
}

}  // namespace wetgran::server
