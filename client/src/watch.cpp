#include "watch.h"

#include <map>
#include <thread>

#include "progress_bar.h"
#include "terminal.h"
#include "wetgran/run/run_state.h"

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

// Says once on stderr why a wait may never end: the daemon has no workers, or nothing has moved (no
// progress, nothing running) for kStallSeconds. Asks GET /v1/health at the start and when stalled.
class StallWatch {
 public:
  static constexpr double kStallSeconds = 60;

  void check(const Context& ctx, const std::vector<Status>& all) {
    double progress = 0;
    int running = 0;
    for (const auto& s : all) {
      progress += s.progress;
      running += s.sweep ? s.running : s.state == to_string(wetgran::RunState::Running);
    }
    const auto now = std::chrono::steady_clock::now();
    if (!started_ || progress != progress_ || running > 0) {
      progress_ = progress;
      since_ = now;
    }
    const bool first = !started_;
    started_ = true;
    const bool stalled = std::chrono::duration<double>(now - since_).count() >= kStallSeconds;
    if (warned_ || !(first || stalled)) return;
    int workers = -1;
    try {
      workers = ctx.api.get("/v1/health").value("workers", -1);
    } catch (const std::exception&) {
      // the next status poll reports an unreachable daemon
    }
    if (workers == 0) {
      ctx.err << "wgclient: warning: the daemon has no workers (started with --workers 0): nothing it has "
                 "queued will run; waiting anyway (Ctrl-C to stop)\n";
      warned_ = true;
    } else if (stalled) {
      ctx.err << "wgclient: warning: nothing has moved for " << static_cast<int>(kStallSeconds)
              << " s (no progress, nothing running; the daemon has " << workers
              << " workers, busy with other runs?); waiting anyway (Ctrl-C to stop)\n";
      warned_ = true;
    }
  }

 private:
  bool started_ = false, warned_ = false;
  double progress_ = 0;
  std::chrono::steady_clock::time_point since_;
};

}  // namespace

std::vector<Status> watch(const Context& ctx, const std::vector<std::string>& ids, const View& view,
                          const WatchOptions& options) {
  EtaTracker eta;
  StallWatch stall;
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
    if (!finished) stall.check(ctx, all);
    if (block) block->draw(view(all, terminal_width()));
    if (finished) {
      if (block) options.keep_view ? block->finish() : block->clear();
      return all;
    }
    std::this_thread::sleep_for(options.interval);
  }
}

}  // namespace wgclient
