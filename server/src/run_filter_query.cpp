#include "run_filter_query.h"

#include "problem.h"
#include "wetgran/parameters/run_parameters.h"

namespace wetgran::server {

std::vector<std::string> run_filter_names() { return {"state", "protocol", "phi", "eps", "L", "shear_rate", "sweep"}; }

RunFilter run_filter_from_query(const Query& q) {
  RunFilter f;
  if (auto s = q.text("state")) {
    f.state = run_state_from_string(*s);
    if (!f.state) throw unprocessable("unknown state '" + *s + "'", "state", kRunStatesAllowed);
  }
  const auto number = [&](const char* name) -> std::optional<double> {
    if (auto v = q.parameter(run_parameter(name))) return v->get<double>();
    return std::nullopt;
  };
  f.phi = number("phi");
  f.eps = number("eps");
  f.L = number("L");
  f.shear_rate = number("shear_rate");
  if (auto p = q.parameter(run_parameter("protocol"))) f.protocol = protocol_from_string(p->get<std::string>());
  f.sweep = q.text("sweep");
  return f;
}

}  // namespace wetgran::server
