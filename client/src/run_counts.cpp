#include "run_counts.h"

#include "format.h"
#include "wetgran/run/run_spec.h"

namespace wgclient {
namespace {

constexpr int kMaxCounted = 1000000;

using wetgran::RunState;

std::string state_list(StateCounts c) {
  std::string out;
  for (RunState s : {RunState::Done, RunState::Failed, RunState::Cancelled, RunState::Queued, RunState::Running})
    if (c[s] > 0) append_item(out, ", ", std::to_string(c[s]) + " " + to_string(s));
  return out;
}

}  // namespace

int& StateCounts::operator[](RunState s) {
  switch (s) {
    case RunState::Queued: return queued;
    case RunState::Running: return running;
    case RunState::Done: return done;
    case RunState::Failed: return failed;
    case RunState::Cancelled: return cancelled;
  }
  return failed;  // not reached: every state has its case
}

CountsByPhi count_runs(const Api& api, double eps, double L, std::optional<double> phi,
                       const std::vector<RunState>& states) {
  CountsByPhi out;
  const auto tally = [&](const std::optional<std::string>& state) {
    Query q;
    q.add("protocol", wetgran::to_string(wetgran::Protocol::Shear)).add("eps", eps).add("L", L);
    q.add_if("phi", phi).add_if("state", state);
    for (const auto& r : api.get_pages("/v1/runs", "runs", q, kMaxCounted)) {
      const auto params = r.value("params", nlohmann::json::object());
      StateCounts& c = out[params.value("phi", 0.0)];
      if (const auto s = wetgran::kRunStateNames.find(r.value("state", std::string()))) ++c[*s];
    }
  };
  if (states.empty()) tally(std::nullopt);
  for (RunState s : states) tally(std::string(to_string(s)));
  return out;
}

std::string explain_empty(const CountsByPhi& all, double eps, double L, std::optional<double> phi, bool window) {
  const std::string point =
      (phi ? "phi = " + sig(*phi, 6) + ", " : std::string()) + "eps = " + sig(eps, 6) + ", L = " + sig(L, 6);
  StateCounts here;
  for (const auto& [p, c] : all) {
    if (phi && p != *phi) continue;
    here.done += c.done, here.failed += c.failed, here.cancelled += c.cancelled;
    here.queued += c.queued, here.running += c.running;
  }
  if (here.total() == 0) {
    std::string others;
    for (const auto& [p, c] : all) append_item(others, "; ", "phi = " + sig(p, 6) + " (" + state_list(c) + ")");
    if (phi && !others.empty()) return "no runs at " + point + "; the runs at this eps and L are at " + others;
    return "no runs at " + point + " (wgclient list shows the runs stored)";
  }
  std::string why = "runs at " + point + ": " + state_list(here);
  if (here.done > 0)
    why += std::string("; no done run has the ") + (window ? "window averages" : "stripe profiles") +
           " the uniform-shear filter needs (runs made with --param " + (window ? "window" : "profiles") + "=false)";
  else
    why += "; none is done yet";
  if (here.queued + here.running > 0) why += " (wgclient status --watch follows the rest)";
  if (here.failed + here.cancelled > 0) why += " (wgclient retry ID queues a failed or cancelled run again)";
  return why;
}

}  // namespace wgclient
