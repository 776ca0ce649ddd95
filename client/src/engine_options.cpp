#include "engine_options.h"

#include "errors.h"

namespace wgclient {

void add_engine_options(CLI::App& cmd, EngineOptions& o) {
  const std::string g = "Engine options (default: the daemon's; docs/result-format.md lists defaults and ranges)";
  cmd.add_option("--strain", o.strain, "total strain gammadot t (default 10)")->group(g);
  cmd.add_option("--strain-skip", o.strain_skip, "measurement starts at this strain (default 4)")->group(g);
  cmd.add_option("--snapshots", o.snapshots, "snapshots over [strain-skip, strain] (default 150)")->group(g);
  cmd.add_option("--C", o.C, "repulsion hardness C (default 1e4)")->group(g);
  cmd.add_option("--alpha", o.alpha, "repulsion exponent alpha (default 1.5, Hertz)")->group(g);
  cmd.add_option("--dt", o.dt, "time step in tau, or 'auto' (default)")->group(g);
  cmd.add_option("--dt-factor", o.dt_factor, "multiplies the automatic time step (default 1)")->group(g);
  cmd.add_option("--integrator", o.integrator, "gear5 (default) or verlet")
      ->check(CLI::IsMember({"gear5", "verlet"}))
      ->group(g);
  cmd.add_option("--priority", o.priority, "queue priority (higher runs first)")->group(g);
  cmd.add_option("--param", o.params, "any other run-spec field, KEY=VALUE (VALUE as JSON: true, 0.3, \"x\")")
      ->group(g);
}

void apply_engine_options(const EngineOptions& o, nlohmann::json& body) {
  if (o.strain) body["strain"] = *o.strain;
  if (o.strain_skip) body["strain_skip"] = *o.strain_skip;
  if (o.snapshots) body["snapshots"] = *o.snapshots;
  if (o.C) body["C"] = *o.C;
  if (o.alpha) body["alpha"] = *o.alpha;
  if (o.dt_factor) body["dt_factor"] = *o.dt_factor;
  if (o.integrator) body["integrator"] = *o.integrator;
  if (o.priority) body["priority"] = *o.priority;
  if (o.dt) {
    if (*o.dt == "auto") {
      body["dt"] = "auto";
    } else {
      std::size_t used = 0;
      double v = 0;
      try {
        v = std::stod(*o.dt, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != o.dt->size()) throw UsageError("--dt '" + *o.dt + "': a number (tau) or 'auto'");
      body["dt"] = v;
    }
  }
  for (const auto& kv : o.params) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw UsageError("--param '" + kv + "': expected KEY=VALUE");
    const std::string key = kv.substr(0, eq), value = kv.substr(eq + 1);
    nlohmann::json v = nlohmann::json::parse(value, nullptr, false);
    body[key] = v.is_discarded() ? nlohmann::json(value) : v;
  }
}

}  // namespace wgclient
