// AnalysisPool: the threads that compute the analysis requests (GET /v1/fits, /v1/shear-bands), so that
// a slow fit (digests recomputed for another threshold, many bootstrap replicas) never holds an HTTP
// thread. At most threads + max_waiting requests are admitted at once (computing or waiting for a
// thread); try_submit refuses the next one, which the Api answers with 503 and Retry-After.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>

#include <boost/asio/thread_pool.hpp>

namespace wetgran::server {

class AnalysisPool {
 public:
  AnalysisPool(unsigned threads, std::size_t max_waiting);
  ~AnalysisPool();
  AnalysisPool(const AnalysisPool&) = delete;
  AnalysisPool& operator=(const AnalysisPool&) = delete;

  // Queues job for a pool thread; false when the pool is full or shut down (job is then dropped unrun).
  // A job that throws is logged; it does not stop its thread.
  bool try_submit(std::function<void()> job);

  // Lets the running jobs finish, drops the waiting ones (destroying them here) and joins the threads.
  // Later try_submit calls return false. Idempotent.
  void shutdown();

  unsigned threads() const { return threads_; }
  std::size_t max_waiting() const { return max_waiting_; }
  std::size_t admitted() const { return admitted_.load(); }  // computing or waiting now

 private:
  const unsigned threads_;
  const std::size_t max_waiting_;
  std::atomic<std::size_t> admitted_{0};
  std::mutex mu_;  // guards pool_ against shutdown
  std::unique_ptr<boost::asio::thread_pool> pool_;
};

}  // namespace wetgran::server
