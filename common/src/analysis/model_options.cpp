#include "wetgran/analysis/model_options.h"

#include "wetgran/analysis/hard_disk_limit.h"
#include "wetgran/analysis/option_sets.h"

namespace wetgran::analysis {

namespace {
// Run-parameter names (wetgran/parameters/run_parameters.h) of the model options.
constexpr const char* kModelOptions[] = {"C", "alpha", "integrator", "dt", "dt_factor", "velocity_noise"};
}  // namespace

nlohmann::json model_options(const nlohmann::json& params) {
  nlohmann::json out = nlohmann::json::object();
  for (const char* name : kModelOptions)
    if (params.contains(name)) out[name] = params[name];
  return out;
}

ModelChoice choose_model(const std::vector<CosineDigest>& runs,
                         const std::function<std::string(const CosineDigest&)>& model_of, double eps) {
  ModelChoice out;
  OptionChoice choice;
  out.runs = choose_set_by(runs, model_of, false, choice);
  out.model = choice.options.empty() ? nlohmann::json::object() : nlohmann::json::parse(choice.options);
  if (!choice.others.empty()) {
    std::string model;
    for (const auto& [k, v] : out.model.items())
      model += (model.empty() ? "" : ", ") + k + " = " + (v.is_string() ? v.get<std::string>() : v.dump());
    out.warnings.push_back(std::to_string(choice.left_out) + " cosine runs of " + std::to_string(choice.others.size()) +
                           " other models left out: F_c is of the model with most runs (" + model +
                           "); choose another with the run filters (e.g. C)");
  }
  if (auto w = hard_disk_warning(eps, out.model)) out.warnings.push_back(*w);
  return out;
}

bool same_model(const RunDigest& d, const nlohmann::json& model) {
  if (d.protocol.empty()) return true;
  const nlohmann::json options = nlohmann::json::parse(d.protocol);
  for (const auto& [k, v] : model.items())
    if (!options.contains(k) || options[k] != v) return false;
  return true;
}

}  // namespace wetgran::analysis
