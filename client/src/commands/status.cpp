// wgclient status [ID...] [--watch]: a table of runs and sweeps (state, progress, ETA, CPU time).
// Without ids: what is queued or running now, and the sweeps not finished.
#include <algorithm>
#include <memory>

#include "commands.h"
#include "exit_codes.h"
#include "format.h"
#include "status_view.h"
#include "watch.h"
#include "wetgran/run/run_state.h"

namespace wgclient {
namespace {

struct StatusOptions {
  std::vector<std::string> ids;
  bool watch = false;
  double interval = 1.0;
};

constexpr int kMaxListed = 100000;

// Running runs, sweeps not finished, and queued runs that are in none of those sweeps (a sweep's
// queued runs are summed up in its row).
std::vector<std::string> active_ids(const Context& ctx) {
  std::vector<std::string> ids, sweeps;
  for (const auto& r : ctx.api.get_pages("/v1/runs", "runs", Query().add("state", to_string(wetgran::RunState::Running)), kMaxListed))
    ids.push_back(r.value("id", ""));
  for (const auto& s : ctx.api.get_pages("/v1/sweeps", "sweeps", Query(), kMaxListed))
    if (!s.value("finished", true)) sweeps.push_back(s.value("id", ""));
  for (const auto& r : ctx.api.get_pages("/v1/runs", "runs", Query().add("state", to_string(wetgran::RunState::Queued)), kMaxListed)) {
    bool in_listed_sweep = false;
    for (const auto& s : r.value("sweeps", nlohmann::json::array()))
      in_listed_sweep = in_listed_sweep || std::find(sweeps.begin(), sweeps.end(), s.get<std::string>()) != sweeps.end();
    if (!in_listed_sweep) ids.push_back(r.value("id", ""));
  }
  ids.insert(ids.end(), sweeps.begin(), sweeps.end());
  return ids;
}

void print(const Context& ctx, const std::vector<Status>& all) {
  if (ctx.options.json) {
    nlohmann::json docs = nlohmann::json::array();
    for (const auto& s : all) docs.push_back(s.record);
    ctx.print_json(docs);
  } else {
    ctx.out << status_tables(all, false);
  }
}

int run_status(Context& ctx, const StatusOptions& o) {
  std::vector<std::string> ids = o.ids.empty() ? active_ids(ctx) : o.ids;
  if (ids.empty()) {
    if (ctx.options.json) {
      ctx.print_json(nlohmann::json::array());
    } else {
      const auto h = ctx.api.get("/v1/health");
      std::string counts;
      const auto runs = h.value("runs", nlohmann::json::object());
      for (const auto& [state, n] : runs.items())
        append_item(counts, ", ", std::to_string(n.get<int>()) + " " + state);
      ctx.out << "nothing queued or running at " << ctx.api.url().text << " (runs: " << counts
              << "; see wgclient list)\n";
    }
    return kExitOk;
  }
  if (!o.watch) {
    std::vector<Status> all;
    for (const auto& id : ids) all.push_back(fetch_status(ctx.api, id));
    print(ctx, all);
    return kExitOk;
  }
  WatchOptions w;
  w.interval = std::chrono::milliseconds(static_cast<long>(o.interval * 1000));
  w.keep_view = true;
  const View view = [](const std::vector<Status>& all, int) { return status_tables(all, true); };
  const auto final = watch(ctx, ids, view, w);
  if (!ctx.live()) print(ctx, final);
  return kExitOk;
}

}  // namespace

Command add_status(CLI::App& app) {
  auto o = std::make_shared<StatusOptions>();
  CLI::App* cmd = app.add_subcommand("status", "Table of runs and sweeps: state, progress, ETA, CPU time");
  cmd->add_option("ids", o->ids, "run ids (16 hex digits) and sweep ids (s1, s2, ...); default: all active");
  cmd->add_flag("--watch", o->watch, "refresh (with progress bars on a terminal) until all are done");
  cmd->add_option("--interval", o->interval, "seconds between refreshes with --watch")
      ->check(CLI::Range(0.05, 3600.0))
      ->capture_default_str();
  return {cmd, [o](Context& ctx) { return run_status(ctx, *o); }};
}

}  // namespace wgclient
