#include "watch.h"

#include <map>
#include <thread>

#include "progress_bar.h"
#include "terminal.h"

namespace wgclient {
namespace {

// Progress rate observed since watching began, for sweeps (a run's ETA comes from the daemon).
class EtaTracker {
 public:
  void refine(Status& s) {
    const auto now = std::chrono::steady_clock::now();
    auto [it, first] = start_.try_emplace(s.id, Sample{now, s.progress});
    if (first || s.finished || !s.sweep) return;
    const double dt = std::chrono::duration<double>(now - it->second.time).count();
    const double dp = s.progress - it->second.progress;
    if (dt >= 3 && dp > 0) s.eta = (1 - s.progress) * dt / dp;
  }

 private:
  struct Sample {
    std::chrono::steady_clock::time_point time;
    double progress;
  };
  std::map<std::string, Sample> start_;
};

}  // namespace

std::vector<Status> watch(const Context& ctx, const std::vector<std::string>& ids, const View& view,
                          const WatchOptions& options) {
  EtaTracker eta;
  std::optional<LiveBlock> block;
  if (ctx.live()) block.emplace(ctx.out);
  for (;;) {
    std::vector<Status> all;
    bool finished = true;
    for (const auto& id : ids) {
      Status s = fetch_status(ctx.api, id);
      eta.refine(s);
      finished = finished && s.finished;
      all.push_back(std::move(s));
    }
    if (block) block->draw(view(all, terminal_width()));
    if (finished) {
      if (block) options.keep_view ? block->finish() : block->clear();
      return all;
    }
    std::this_thread::sleep_for(options.interval);
  }
}

}  // namespace wgclient
