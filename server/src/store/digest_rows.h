// The analysis digests of done runs: a shear run's digest per variant (the digests table, keyed by its point)
// and a cosine run's digest (its results row), written with the run's change to done; and a generation per
// (eps, L) slice, which changes whenever a run of the slice becomes done, so that caches of digests and fits
// over the slice know when they are stale.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "store/completion.h"

namespace wetgran::server {

class StoreConnection;
namespace sql {
class Database;
}

struct DigestRow {
  double phi = 0;
  std::string json;
  std::string run_id;
};

// The stored digest of one done cosine run.
struct CosineDigestRow {
  std::string id;
  double phi = 0, eps = 0, L = 0;
  std::string json;
};

// The point of a shear run, the key of its digests.
struct DigestPoint {
  double phi = 0, eps = 0, L = 0, shear_rate = 0;
};

class DigestRows {
 public:
  explicit DigestRows(StoreConnection& conn) : conn_(conn) {}

  // Stored digests of done shear runs for (eps, L[, phi]) in one variant, ordered by phi.
  std::vector<DigestRow> digests(int variant, double eps, double L, std::optional<double> phi);
  // The digests of done cosine runs that have one, at the given phi, eps, L (each optional: all), ordered by
  // eps, L, phi, then submission.
  std::vector<CosineDigestRow> cosine_digests(std::optional<double> phi, std::optional<double> eps,
                                              std::optional<double> L);
  // Changes (after the commit) whenever a run of the (eps, L) slice becomes done: caches of digests
  // and fits over that slice are valid while it stays the same.
  std::uint64_t slice_generation(double eps, double L) const;

  // The digests of run `run_seq` at `point`, one row per variant it has, on the writer connection inside the
  // caller's transaction.
  static void write_locked(sql::Database& db, std::int64_t run_seq, const DigestPoint& point,
                           const std::array<std::optional<std::string>, kDigestVariants>& digests);
  // A run of the (eps, L) slice became done (called after its transaction committed).
  void bump_slice(double eps, double L);

 private:
  StoreConnection& conn_;
  mutable std::mutex generation_mu_;
  std::map<std::pair<double, double>, std::uint64_t> slice_generation_;
  std::uint64_t generation_counter_ = 0;
};

}  // namespace wetgran::server
