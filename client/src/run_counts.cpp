#include "run_counts.h"

#include "format.h"
#include "wetgran/run_spec.h"

namespace wgclient {
namespace {

constexpr int kMaxCounted = 1000000;

std::string state_list(const StateCounts& c) {
  std::string out;
  const std::pair<const char*, int> items[] = {
      {"done", c.done}, {"failed", c.failed}, {"cancelled", c.cancelled}, {"queued", c.queued}, {"running", c.running}};
  for (const auto& [name, n] : items)
    if (n > 0) append_item(out, ", ", std::to_string(n) + " " + name);
  return out;
}

}  // namespace

CountsByPhi count_runs(const Api& api, double eps, double L, std::optional<double> phi,
                       const std::vector<std::string>& states) {
  CountsByPhi out;
  const auto tally = [&](const std::optional<std::string>& state) {
    Query q;
    q.add("protocol", wetgran::to_string(wetgran::Protocol::Shear)).add("eps", eps).add("L", L);
    q.add_if("phi", phi).add_if("state", state);
    for (const auto& r : api.get_pages("/v1/runs", "runs", q, kMaxCounted)) {
      const auto params = r.value("params", nlohmann::json::object());
      StateCounts& c = out[params.value("phi", 0.0)];
      const std::string s = r.value("state", std::string());
      if (s == "done")
        ++c.done;
      else if (s == "failed")
        ++c.failed;
      else if (s == "cancelled")
        ++c.cancelled;
      else if (s == "queued")
        ++c.queued;
      else if (s == "running")
        ++c.running;
    }
  };
  if (states.empty()) tally(std::nullopt);
  for (const auto& s : states) tally(s);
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
