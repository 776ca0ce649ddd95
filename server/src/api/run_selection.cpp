#include "api/run_selection.h"

#include <limits>
#include <map>

#include "wetgran/run/run_extension.h"
#include "wetgran/run/run_spec.h"

namespace wetgran::server {
namespace {

constexpr int kAll = std::numeric_limits<int>::max();

// The length a run was asked to reach (strain, or time for a cosine run): what an extension increases.
double run_length(const RunRow& r) {
  const RunSpec spec = run_spec_from_json(r.params);
  return r.params.at(run_length_name(spec)).get<double>();
}

}  // namespace

std::map<std::string, std::string> superseded_runs(Store& store, const RunFilter& f) {
  RunFilter point;
  point.state = RunState::Done;
  point.protocol = f.protocol;
  point.phi = f.phi;
  point.eps = f.eps;
  point.L = f.L;
  const std::vector<RunRow> done = store.runs().list_runs(point, 0, kAll);
  std::map<std::string, const RunRow*> by_id;
  for (const auto& r : done) by_id[r.id] = &r;
  const auto root = [&](const RunRow& r) {
    const RunRow* at = &r;
    for (std::size_t hops = 0; at->parent && hops < done.size(); ++hops) {
      auto it = by_id.find(*at->parent);
      if (it == by_id.end()) break;
      at = it->second;
    }
    return at->id;
  };
  std::map<std::string, std::vector<const RunRow*>> chains;
  for (const auto& r : done) chains[root(r)].push_back(&r);
  std::map<std::string, std::string> out;
  for (const auto& [root_id, members] : chains) {
    if (members.size() < 2) continue;
    const RunRow* best = nullptr;
    double best_length = 0;
    for (const RunRow* r : members) {
      const double length = run_length(*r);
      if (!best || length > best_length || (length == best_length && r->seq > best->seq)) {
        best = r;
        best_length = length;
      }
    }
    for (const RunRow* r : members)
      if (r != best) out[r->id] = best->id;
  }
  return out;
}

SelectedRuns select_done_runs(Store& store, RunFilter filter) {
  filter.state = RunState::Done;
  const std::map<std::string, std::string> superseded = superseded_runs(store, filter);
  SelectedRuns out;
  for (auto& r : store.runs().list_runs(filter, 0, kAll)) {
    if (superseded.count(r.id)) {
      out.superseded.push_back(std::move(r));
    } else {
      out.ids.insert(r.id);
      out.runs.push_back(std::move(r));
    }
  }
  return out;
}

}  // namespace wetgran::server
