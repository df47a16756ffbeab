#pragma once
// A memo table bounded in bytes, least-recently-used eviction, thread-safe. For memos whose keys
// recur (a solver revisiting a point, candidates whose tracks coincide) but whose number of
// distinct keys is unbounded (a long GA run, a refined grid): a value evicted is recomputed when
// asked again, so a memo of a pure function gives the same results at every capacity, only slower.
//
// Policy: put() inserts (or replaces) and then evicts least-recently-used entries (get() and put()
// count as uses) until bytes() <= capacity_bytes() or only the newest entry is left; so the table
// never holds more than max(capacity, the newest entry) bytes. An entry's bytes are charged by the
// `cost` function given at construction (key and value payload) plus kNodeOverhead for the table's
// own nodes.
#include <cstddef>
#include <functional>
#include <list>
#include <map>
#include <mutex>
#include <optional>
#include <utility>

namespace areabench {

struct LruCacheStats {
  std::size_t entries = 0;
  std::size_t bytes = 0;  // charged, see the header comment
  std::size_t capacity_bytes = 0;
  long long hits = 0, misses = 0, evictions = 0;
};

template <class K, class V, class Compare = std::less<K>>
class LruCache {
 public:
  // Bytes of the std::map and std::list nodes around one entry (pointers, colour, size field),
  // an estimate for 64-bit libstdc++ / libc++.
  static constexpr std::size_t kNodeOverhead = 96;
  using Cost = std::function<std::size_t(const K&, const V&)>;

  LruCache(std::size_t capacity_bytes, Cost cost) : capacity_(capacity_bytes), cost_(std::move(cost)) {}

  // A copy of the value for k (marks it used), or nullopt (counted as a miss).
  std::optional<V> get(const K& k) {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = map_.find(k);
    if (it == map_.end()) {
      ++misses_;
      return std::nullopt;
    }
    ++hits_;
    order_.splice(order_.end(), order_, it->second);
    return it->second->value;
  }

  void put(const K& k, V v) {
    std::lock_guard<std::mutex> lock(mu_);
    const std::size_t b = cost_(k, v) + kNodeOverhead;
    auto it = map_.find(k);
    if (it != map_.end()) {
      bytes_ -= it->second->bytes;
      it->second->value = std::move(v);
      it->second->bytes = b;
      order_.splice(order_.end(), order_, it->second);
    } else {
      it = map_.emplace(k, order_.end()).first;
      it->second = order_.insert(order_.end(), Entry{&it->first, std::move(v), b});
    }
    bytes_ += b;
    while (bytes_ > capacity_ && map_.size() > 1) {
      const Entry& victim = order_.front();
      bytes_ -= victim.bytes;
      const auto node = map_.find(*victim.key);  // victim.key points into this node
      order_.pop_front();
      map_.erase(node);
      ++evictions_;
    }
  }

  void clear() {
    std::lock_guard<std::mutex> lock(mu_);
    order_.clear();
    map_.clear();
    bytes_ = 0;
  }

  LruCacheStats stats() const {
    std::lock_guard<std::mutex> lock(mu_);
    return {map_.size(), bytes_, capacity_, hits_, misses_, evictions_};
  }
  std::size_t capacity_bytes() const { return capacity_; }

  // Calls f(key, value) for every entry, least recently used first (under the lock: f must not
  // call back into this cache).
  template <class F>
  void for_each(F&& f) const {
    std::lock_guard<std::mutex> lock(mu_);
    for (const Entry& e : order_) f(*e.key, e.value);
  }

 private:
  struct Entry {
    const K* key;  // the key of the map node that points here (map nodes do not move)
    V value;
    std::size_t bytes;
  };
  std::size_t capacity_;
  Cost cost_;
  mutable std::mutex mu_;
  std::list<Entry> order_;  // least recently used first
  std::map<K, typename std::list<Entry>::iterator, Compare> map_;
  std::size_t bytes_ = 0;
  long long hits_ = 0, misses_ = 0, evictions_ = 0;
};

}  // namespace areabench
