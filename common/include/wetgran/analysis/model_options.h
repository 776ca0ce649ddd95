// The model a run simulates beyond its point (phi, eps, L) and its drive: the run parameters every protocol
// has that change the physics -- the repulsion's hardness C and exponent alpha, the integrator, dt, dt_factor
// and velocity_noise. The critical force takes the cosine runs of one model per point (docs/analysis.md,
// Which runs the critical force takes), and reads the shear runs of the same model beside them.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "wetgran/analysis/cosine_digest.h"
#include "wetgran/analysis/digest.h"

namespace wetgran::analysis {

// The model options among a run's params (to_json(RunSpec)), as a JSON object holding those present.
nlohmann::json model_options(const nlohmann::json& params);

// The cosine runs of one point that its critical force takes: those of the model with most runs (on a tie,
// the model whose canonical JSON sorts first; runs of an unknown model go with it). Runs of another C or
// integrator bracket another force, so models are never pooled.
struct ModelChoice {
  std::vector<CosineDigest> runs;     // the runs of the model taken, in their order
  nlohmann::json model;               // its options (model_options); empty object when unknown
  std::vector<std::string> warnings;  // the runs of other models left out; outside the hard-disk limit
};
// `model_of(d)`: the canonical JSON of a digest's model options (empty: unknown); `eps` the point's.
ModelChoice choose_model(const std::vector<CosineDigest>& runs,
                         const std::function<std::string(const CosineDigest&)>& model_of, double eps);

// Whether a shear digest's protocol options (RunDigest::protocol) hold every value of `model`; a digest whose
// options are unknown matches.
bool same_model(const RunDigest& d, const nlohmann::json& model);

}  // namespace wetgran::analysis
