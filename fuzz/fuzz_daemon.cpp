#include "fuzz_daemon.h"

#include <stdlib.h>

#include <cstdio>
#include <stdexcept>
#include <system_error>

#include <nlohmann/json.hpp>

#include "daemon/clock.h"
#include "store/ingest.h"
#include "exec/local_executor.h"
#include "daemon/log.h"
#include "exec/run_queue.h"
#include "store/store.h"
#include "wetgran/engine.h"
#include "wetgran/run/run_spec.h"

#ifndef WETGRAN_FUZZ_WEB_ROOT
#define WETGRAN_FUZZ_WEB_ROOT ""
#endif

namespace wetgran::fuzz {

namespace fs = std::filesystem;
using namespace wetgran::server;

namespace {

constexpr double kCreatedAt = 1.7e9;  // fixed submission time of the template's runs (s since the epoch)

// A run of well under a second: the point the template's done runs share, at one rate and seed.
RunSpec tiny_spec(double shear_rate, std::uint64_t seed) {
  return run_spec_from_json({{"phi", 0.7},
                             {"eps", 0.05},
                             {"L", 8},
                             {"shear_rate", shear_rate},
                             {"seed", seed},
                             {"strain", 1.0},
                             {"strain_skip", 0.5},
                             {"snapshots", 5},
                             {"frame", seed == 1}});
}

// The result with every figure that depends on the machine or the moment (CPU and wall times, the times
// and host of its provenance) set to fixed values, so that the template, and the answers made from it, are
// the same bytes on every machine: the fuzzers' coverage feedback, and so the inputs they try, must not
// depend on them.
nlohmann::json without_measured_times(nlohmann::json j) {
  if (j.is_array()) {
    for (auto& v : j) v = without_measured_times(std::move(v));
  } else if (j.is_object()) {
    for (auto& [key, v] : j.items()) {
      if (key.find("cpu") != std::string::npos || key.find("wall") != std::string::npos) {
        if (v.is_number()) v = 0.1;
      } else if (key.ends_with("_at") && v.is_string()) {
        v = "2023-11-14T22:13:20Z";
      } else if (key == "host" && v.is_string()) {
        v = "fuzz";
      } else {
        v = without_measured_times(std::move(v));
      }
    }
  }
  return j;
}

std::vector<std::string> make_template(const std::string& path) {
  StoreOptions so;
  so.readers = 1;
  Store store(path, so);
  std::vector<std::string> done;
  for (double rate : {0.05, 0.1, 0.2})
    for (std::uint64_t seed : {1, 2}) {
      const RunSpec spec = tiny_spec(rate, seed);
      const RunResult result = run_simulation(spec);
      if (result.status != wetgran::RunStatus::Ok) throw std::runtime_error("template run failed: " + result.error);
      const std::string id = spec_hash(spec);
      store.runs().import_done(spec, 0, make_completion(without_measured_times(to_json(result)), id, 0.1, 0.1), kCreatedAt);
      done.push_back(id);
    }
  // failed (claimed, then failed), cancelled and queued runs at the same point
  store.runs().submit(tiny_spec(0.4, 1), 5);
  if (auto r = store.runs().claim_next()) store.runs().fail(r->id, "step 12 (t = 0.1): overlap beyond 0.25 R_s", 0.1, 0.1);
  const auto cancelled = store.runs().submit(tiny_spec(0.4, 2), 0);
  store.runs().cancel(cancelled.run.id);
  store.runs().submit(tiny_spec(0.8, 1), 0);
  SweepRequest sweep;
  sweep.request = {{"phi", 0.7}, {"eps", 0.05}, {"L", 8}, {"shear_rate", {0.05, 0.1}}, {"seeds", 1}};
  sweep.specs = {tiny_spec(0.05, 1), tiny_spec(0.1, 1)};
  sweep.idempotency_key = "fuzz-sweep";
  sweep.request_hash = "0000000000000000";
  store.sweeps().create_sweep(sweep);
  return done;
}

}  // namespace

struct FuzzDaemon::Working {
  explicit Working(const std::string& path) : store(path, store_options()), queue(store), executor(0, LocalOptions{}, queue) {
    queue.attach(executor);
    ApiOptions ao;
    ao.token = kToken;
    ao.web_root = WETGRAN_FUZZ_WEB_ROOT;
    ao.admission.max_sweep_runs = kMaxSweepRuns;
    api = std::make_unique<Api>(store, queue, ao);
  }
  static StoreOptions store_options() {
    StoreOptions so;
    so.readers = 1;
    return so;
  }
  Store store;
  RunQueue queue;
  LocalExecutor executor;
  std::unique_ptr<Api> api;
};

FuzzDaemon& FuzzDaemon::instance() {
  static FuzzDaemon d;
  return d;
}

FuzzDaemon::FuzzDaemon() {
  Log::set_level(LogLevel::Error);  // internal errors are still printed (and are findings)
  freeze_clocks(kCreatedAt + 3600);  // every time the handler records or reports, the same on every run
  std::string tmpl = (fs::temp_directory_path() / "wetgran-fuzz-XXXXXX").string();
  if (!mkdtemp(tmpl.data())) throw std::system_error(errno, std::generic_category(), "mkdtemp");
  dir_ = tmpl;
  done_ids_ = make_template((dir_ / "template.db").string());
  open_working_copy();
}

FuzzDaemon::~FuzzDaemon() {
  close_working_copy();
  std::error_code ec;
  fs::remove_all(dir_, ec);
}

void FuzzDaemon::close_working_copy() {
  working_.reset();
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(dir_ / (std::string("work.db") + suffix), ec);
}

void FuzzDaemon::open_working_copy() {
  close_working_copy();
  for (const char* suffix : {"", "-wal"})  // the template is closed, so normally checkpointed (no -wal)
    if (fs::exists(dir_ / (std::string("template.db") + suffix)))
      fs::copy_file(dir_ / (std::string("template.db") + suffix), dir_ / (std::string("work.db") + suffix));
  working_ = std::make_unique<Working>((dir_ / "work.db").string());
  uses_ = 0;
}

const Api& FuzzDaemon::api() {
  if (++uses_ > kRecycleEvery) open_working_copy();
  return *working_->api;
}

}  // namespace wetgran::fuzz
