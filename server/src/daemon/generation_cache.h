// GenerationCache: a small thread-safe LRU cache whose entries are valid for one "generation" of
// their source (Store::slice_generation): an entry made at another generation is recomputed. Used for
// the digests and the fit / shear-band documents of an (eps, L) slice, which change only when a run of
// that slice becomes done.
#pragma once

#include <cstdint>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

namespace wetgran::server {

template <class V>
class GenerationCache {
 public:
  explicit GenerationCache(std::size_t capacity) : capacity_(capacity) {}

  // The value for key at this generation; computed (outside the lock) when missing or stale.
  std::shared_ptr<const V> get(const std::string& key, std::uint64_t generation, const std::function<V()>& compute) {
    {
      std::lock_guard<std::mutex> g(mu_);
      auto it = map_.find(key);
      if (it != map_.end() && it->second.generation == generation) {
        lru_.splice(lru_.begin(), lru_, it->second.pos);
        return it->second.value;
      }
    }
    auto value = std::make_shared<const V>(compute());
    std::lock_guard<std::mutex> g(mu_);
    auto it = map_.find(key);
    if (it != map_.end()) {
      if (it->second.generation <= generation) {
        it->second.value = value;
        it->second.generation = generation;
      }
      lru_.splice(lru_.begin(), lru_, it->second.pos);
    } else {
      lru_.push_front(key);
      map_.emplace(key, Entry{value, generation, lru_.begin()});
      while (map_.size() > capacity_) {
        map_.erase(lru_.back());
        lru_.pop_back();
      }
    }
    return value;
  }

 private:
  struct Entry {
    std::shared_ptr<const V> value;
    std::uint64_t generation;
    std::list<std::string>::iterator pos;
  };
  std::size_t capacity_;
  mutable std::mutex mu_;
  std::list<std::string> lru_;
  std::unordered_map<std::string, Entry> map_;
};

}  // namespace wetgran::server
