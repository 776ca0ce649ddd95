#include "engine_options.h"

#include "errors.h"
#include "wetgran/parameters/protocol_presets.h"
#include "wetgran/parameters/run_parameters.h"

namespace wgclient {

void add_engine_options(CLI::App& cmd, EngineOptions& o, const std::vector<std::string>& skip, bool required_options) {
  const std::string g = "Run parameters (docs/result-format.md; unset ones take the daemon's defaults)";
  o.run = std::make_unique<wetgran::cli::ParameterOptions>(cmd, wetgran::run_parameters(), g, skip, required_options);
  o.preset_option = wetgran::cli::add_preset_option(cmd, o.preset, g);
  cmd.add_option("--priority", o.priority, "queue priority (higher runs first)");
  cmd.add_option("--param", o.params, "a run parameter by its JSON name, KEY=VALUE (VALUE as JSON: true, 0.3, \"x\")")
      ->group(g);
}

void apply_engine_options(const EngineOptions& o, nlohmann::json& body) {
  try {
    body.update(o.run->given());
  } catch (const wetgran::ValidationError& e) {
    throw UsageError(wetgran::cli::option_for_field(wetgran::run_parameters(), e.field()) + ": " + e.detail() +
                     " (allowed: " + e.allowed() + ")");
  }
  if (o.preset_option && o.preset_option->count() > 0) body[wetgran::kPresetParameter] = o.preset;
  if (o.priority) body["priority"] = *o.priority;
  for (const auto& kv : o.params) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw UsageError("--param '" + kv + "': expected KEY=VALUE");
    const std::string key = kv.substr(0, eq), value = kv.substr(eq + 1);
    nlohmann::json v = nlohmann::json::parse(value, nullptr, false);
    body[key] = v.is_discarded() ? nlohmann::json(value) : v;
  }
}

}  // namespace wgclient
