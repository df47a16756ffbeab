#pragma once
// A small thread-safe cache keyed by an OA data set (node ids and counts, in order). Used where
// the same data set recurs across simulated truths: a non-adaptive track (γ = ∞ yoyo, a graph
// path) projects to the same DataSet in every truth, so the Cholesky of Cov(d', d'), the OA gain
// or a variance reduction (which do not depend on the measured values) are computed once.
// Bounded: keeps the `capacity` most recently inserted entries (FIFO eviction).
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <unordered_map>

#include "areabench/oa/oa.hpp"

namespace areabench::oa {

struct DataSetHash {
  std::size_t operator()(const DataSet& d) const {
    std::uint64_t h = 1469598103934665603ull;  // FNV-1a over (node, count)
    for (const Datum& x : d) {
      h = (h ^ static_cast<std::uint64_t>(x.node)) * 1099511628211ull;
      h = (h ^ static_cast<std::uint64_t>(x.count * 16.0)) * 1099511628211ull;
    }
    return static_cast<std::size_t>(h);
  }
};
struct DataSetEqual {
  bool operator()(const DataSet& a, const DataSet& b) const {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (a[i].node != b[i].node || a[i].count != b[i].count) return false;
    return true;
  }
};

template <class V>
class DataSetCache {
 public:
  explicit DataSetCache(std::size_t capacity = 16) : capacity_(capacity < 1 ? 1 : capacity) {}
  // The cached value for d, else make() (called without the lock held; concurrent misses on the
  // same key may both compute, the first insert wins).
  std::shared_ptr<const V> get(const DataSet& d, const std::function<V()>& make) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      auto it = map_.find(d);
      if (it != map_.end()) {
        ++hits_;
        return it->second;
      }
      ++misses_;
    }
    auto v = std::make_shared<const V>(make());
    std::lock_guard<std::mutex> lock(mu_);
    auto [it, inserted] = map_.emplace(d, v);
    std::shared_ptr<const V> out = it->second;
    if (inserted) {
      order_.push_back(d);
      while (order_.size() > capacity_) {
        map_.erase(order_.front());
        order_.pop_front();
      }
    }
    return out;
  }
  long long hits() const { std::lock_guard<std::mutex> lock(mu_); return hits_; }
  long long misses() const { std::lock_guard<std::mutex> lock(mu_); return misses_; }

 private:
  std::size_t capacity_;
  mutable std::mutex mu_;
  std::unordered_map<DataSet, std::shared_ptr<const V>, DataSetHash, DataSetEqual> map_;
  std::deque<DataSet> order_;
  long long hits_ = 0, misses_ = 0;
};

}  // namespace areabench::oa
