// The daemon-wide bound on responses built from whole decoded results (GET /v1/export and
// GET /v1/runs/{id}/acceptance). Such a response decodes a run's stored result into a DOM, several times its
// text, and then holds a body of the size of that result (the acceptance document, or one run's export rows)
// until a client has read it. Each one takes a hold from a small pool before it decodes anything and keeps it
// until the session has finished writing it, or its connection ended (HttpResponse::hold); a request that
// finds the pool empty is answered at once with 503 "responses-busy" and Retry-After. So however many clients
// stall, at most `capacity` such bodies (and their decodes) are in memory (docs/server.md, Memory).
#pragma once

#include <cstddef>
#include <memory>
#include <mutex>

namespace wetgran::server {

// The pool's size when not configured (--max-large-responses): with the largest admissible result
// (32 MiB of JSON: ~15 MiB of export rows, ~12 MiB of verdicts) 4 holds keep 30 stalled readers under 300 MB.
inline constexpr std::size_t kDefaultMaxLargeResponses = 4;
// Retry-After of the 503 answered when the pool is empty.
inline constexpr int kLargeResponsesRetryAfterSeconds = 2;

class LargeResponses {
 public:
  explicit LargeResponses(std::size_t capacity);

  // A hold (released when its last copy goes), or null when `capacity` holds are out.
  std::shared_ptr<void> try_acquire();

  std::size_t capacity() const { return capacity_; }
  std::size_t in_use() const;

 private:
  void release();

  const std::size_t capacity_;
  mutable std::mutex mu_;
  std::size_t in_use_ = 0;
};

}  // namespace wetgran::server
