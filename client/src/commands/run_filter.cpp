#include "run_filter.h"

#include "wetgran/parameters/run_filters.h"
#include "wetgran/parameters/run_parameters.h"
#include "wetgran/run/run_state.h"

namespace wgclient {

void add_run_filter_options(CLI::App& cmd, RunFilter& f, const std::string& state_help) {
  cmd.add_option("--state", f.state, state_help)
      ->check(CLI::IsMember(wetgran::kRunStateNames.names()));
  const wetgran::Parameter& protocol = wetgran::run_parameter("protocol");
  cmd.add_option(protocol.cli_flag(), f.protocol, "only runs of this protocol")->check(CLI::IsMember(protocol.words));
  cmd.add_option("--phi", f.phi, "only runs at this phi");
  cmd.add_option("--eps", f.eps, "only runs at this eps");
  cmd.add_option("--L", f.L, "only runs at this L");
  cmd.add_option("--shear-rate", f.shear_rate, "only shear runs at this shear rate");
  add_run_selection_options(cmd, f.selection);
}

void add_run_selection_options(CLI::App& cmd, RunSelection& s) {
  const auto names = wetgran::run_selection_names();
  s.values.clear();
  s.values.reserve(names.size());  // the options keep pointers into values
  for (const auto& name : names) s.values.emplace_back(name, std::nullopt);
  for (auto& [name, value] : s.values) {
    if (name == "sweep" || name == "study") {
      cmd.add_option("--" + name, value, "only runs of this " + name);
      continue;
    }
    const wetgran::Parameter& p = wetgran::run_parameter(name);
    cmd.add_option(p.cli_flag(), value, "only runs with " + name + " = this (" + p.allowed() + ")");
  }
}

void add_run_selection_query(Query& q, const RunSelection& s) {
  for (const auto& [name, value] : s.values) q.add_if(name.c_str(), value);
}

void add_run_filter_query(Query& q, const RunFilter& f) {
  q.add_if("state", f.state).add_if("protocol", f.protocol);
  q.add_if("phi", f.phi).add_if("eps", f.eps).add_if("L", f.L);
  q.add_if("shear_rate", f.shear_rate);
  add_run_selection_query(q, f.selection);
}

}  // namespace wgclient
