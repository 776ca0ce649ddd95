// The daemon's request handler as the fuzz targets see it: a real Store on a SQLite file in a temp dir,
// a RunQueue with no workers (nothing is ever computed) and the Api with a bearer token and the web
// page's static files. The store starts from a template made once per process: done runs of one
// (phi, eps, L) point at three shear rates (real engine results, so /v1/fits and /v1/shear-bands have
// something to fit), a failed, a cancelled and a queued run, and a sweep. Inputs change the store (they
// submit, cancel, retry), so the working copy is put back to the template every kRecycleEvery inputs:
// a finding then depends on at most that many earlier inputs, and usually on none.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "api/api.h"

namespace wetgran::fuzz {

inline constexpr const char* kToken = "fuzz-token";  // Authorization: Bearer fuzz-token
inline constexpr int kRecycleEvery = 500;
inline constexpr int kMaxSweepRuns = 64;  // keeps one accepted sweep cheap; the check is the same code

class FuzzDaemon {
 public:
  // The process-wide instance (libFuzzer calls the target from one thread).
  static FuzzDaemon& instance();

  // The handler for the next input (puts the store back to the template when due).
  const server::Api& api();

  // Ids of the template's runs, for the seed corpus.
  const std::vector<std::string>& done_ids() const { return done_ids_; }

  ~FuzzDaemon();

 private:
  FuzzDaemon();
  void open_working_copy();
  void close_working_copy();

  struct Working;
  std::filesystem::path dir_;
  std::vector<std::string> done_ids_;
  std::unique_ptr<Working> working_;
  int uses_ = 0;
};

}  // namespace wetgran::fuzz
