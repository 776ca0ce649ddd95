#include "daemon/analysis_pool.h"

#include <algorithm>
#include <exception>
#include <string>

#include <boost/asio/post.hpp>

#include "daemon/log.h"

namespace wetgran::server {

AnalysisPool::AnalysisPool(unsigned threads, std::size_t max_waiting)
    : threads_(std::max(1u, threads)),
      max_waiting_(max_waiting),
      pool_(std::make_unique<boost::asio::thread_pool>(threads_)) {}

AnalysisPool::~AnalysisPool() { shutdown(); }

bool AnalysisPool::try_submit(std::function<void()> job) {
  std::lock_guard<std::mutex> g(mu_);
  if (!pool_) return false;
  if (admitted_.fetch_add(1) >= threads_ + max_waiting_) {
    admitted_.fetch_sub(1);
    return false;
  }
  boost::asio::post(*pool_, [this, job = std::move(job)] {
    try {
      job();
    } catch (const std::exception& e) {
      Log::error(std::string("analysis job failed: ") + e.what());
    } catch (...) {
      Log::error("analysis job failed");
    }
    admitted_.fetch_sub(1);
  });
  return true;
}

void AnalysisPool::shutdown() {
  std::unique_ptr<boost::asio::thread_pool> pool;
  {
    std::lock_guard<std::mutex> g(mu_);
    if (!pool_) return;
    pool_->stop();  // no waiting job starts any more (before try_submit can tell it is shut down)
    pool = std::move(pool_);
  }
  pool->join();  // the running ones finish
  pool.reset();  // the waiting ones are destroyed
}

}  // namespace wetgran::server
