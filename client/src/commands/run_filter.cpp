#include "run_filter.h"

#include "wetgran/parameters/run_parameters.h"

namespace wgclient {

void add_run_filter_options(CLI::App& cmd, RunFilter& f, const std::string& state_help) {
  cmd.add_option("--state", f.state, state_help)
      ->check(CLI::IsMember({"queued", "running", "done", "failed", "cancelled"}));
  const wetgran::Parameter& protocol = wetgran::run_parameter("protocol");
  cmd.add_option(protocol.cli_flag(), f.protocol, "only runs of this protocol")->check(CLI::IsMember(protocol.words));
  cmd.add_option("--phi", f.phi, "only runs at this phi");
  cmd.add_option("--eps", f.eps, "only runs at this eps");
  cmd.add_option("--L", f.L, "only runs at this L");
  cmd.add_option("--shear-rate", f.shear_rate, "only shear runs at this shear rate");
  cmd.add_option("--sweep", f.sweep, "only runs of this sweep");
}

void add_run_filter_query(Query& q, const RunFilter& f) {
  q.add_if("state", f.state).add_if("protocol", f.protocol);
  q.add_if("phi", f.phi).add_if("eps", f.eps).add_if("L", f.L);
  q.add_if("shear_rate", f.shear_rate).add_if("sweep", f.sweep);
}

}  // namespace wgclient
