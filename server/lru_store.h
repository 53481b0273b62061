// A thread-safe map from content ids to immutable values, bounded in bytes,
// that evicts the least recently used entries: the server's store of 2D and
// 3D scenes (scene_store.h, scene3_store.h).
//
// Value must have `size_t ByteSize() const`: the bytes an entry holds (with
// its id) count against the budget. Values are shared, never copied: a Get
// that races with an eviction still holds its value.
//
// Thread-safe: all methods may be called concurrently.

#ifndef PARAPATH_SERVER_LRU_STORE_H_
#define PARAPATH_SERVER_LRU_STORE_H_

#include <cstddef>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace parapath {

template <typename Value>
class LruStore {
 public:
  explicit LruStore(size_t max_bytes) : max_bytes_(max_bytes) {}

  // Stores `value` under `id` unless it is there already (then it only becomes
  // the most recently used). RESOURCE_EXHAUSTED, naming the scene and the
  // --scene-store-bytes flag, when the value alone is larger than the budget.
  [[nodiscard]] absl::Status Put(const std::string& id,
                                 std::shared_ptr<const Value> value) {
    const size_t size = value->ByteSize() + id.size();
    if (size > max_bytes_) {
      return absl::ResourceExhaustedError(absl::StrCat(
          "scene: needs ", size, " bytes, more than the scene store's limit of ",
          max_bytes_, " (--scene-store-bytes)"));
    }
    std::lock_guard<std::mutex> lock(mu_);
    if (auto it = index_.find(id); it != index_.end()) {
      lru_.splice(lru_.begin(), lru_, it->second);
      return absl::OkStatus();
    }
    lru_.push_front({id, std::move(value), size});
    index_[id] = lru_.begin();
    bytes_ += size;
    while (bytes_ > max_bytes_) {
      bytes_ -= lru_.back().bytes;
      index_.erase(lru_.back().id);
      lru_.pop_back();
    }
    return absl::OkStatus();
  }

  // The value stored under `id`, now the most recently used; null when unknown.
  [[nodiscard]] std::shared_ptr<const Value> Get(const std::string& id) {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = index_.find(id);
    if (it == index_.end()) return nullptr;
    lru_.splice(lru_.begin(), lru_, it->second);
    return it->second->value;
  }

  [[nodiscard]] size_t bytes() const {
    std::lock_guard<std::mutex> lock(mu_);
    return bytes_;
  }
  [[nodiscard]] size_t size() const {
    std::lock_guard<std::mutex> lock(mu_);
    return lru_.size();
  }
  [[nodiscard]] size_t max_bytes() const { return max_bytes_; }

 private:
  struct Entry {
    std::string id;
    std::shared_ptr<const Value> value;
    size_t bytes;
  };

  const size_t max_bytes_;
  mutable std::mutex mu_;
  std::list<Entry> lru_;  // GUARDED_BY(mu_): most recently used first.
  std::unordered_map<std::string, typename std::list<Entry>::iterator>
      index_;         // GUARDED_BY(mu_)
  size_t bytes_ = 0;  // GUARDED_BY(mu_)
};

}  // namespace parapath

#endif  // PARAPATH_SERVER_LRU_STORE_H_
