#include "api/large_responses.h"

namespace wetgran::server {

LargeResponses::LargeResponses(std::size_t capacity) : capacity_(capacity) {}

std::shared_ptr<void> LargeResponses::try_acquire() {
  {
    std::lock_guard<std::mutex> g(mu_);
    if (in_use_ >= capacity_) return nullptr;
    ++in_use_;
  }
  // The pool outlives every hold: the Api owns it and the daemon stops every session before the Api goes.
  return std::shared_ptr<void>(static_cast<void*>(this), [](void* p) { static_cast<LargeResponses*>(p)->release(); });
}

std::size_t LargeResponses::in_use() const {
  std::lock_guard<std::mutex> g(mu_);
  return in_use_;
}

void LargeResponses::release() {
  std::lock_guard<std::mutex> g(mu_);
  --in_use_;
}

}  // namespace wetgran::server
