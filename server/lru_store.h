// A thread-safe map from content ids to immutable values of a few kinds,
// bounded in bytes as a whole, that evicts the least recently used entries
// whatever their kind: the server's one store of 2D and 3D scenes
// (SceneStore, scene_store.h), so that --scene-store-bytes bounds both
// together.
//
// Each of Values... must have `size_t ByteSize() const`: the bytes an entry
// holds (with its id) count against the budget. Values are shared, never
// copied: a Get that races with an eviction still holds its value. Ids must
// not repeat across kinds (content ids of different kinds hash different
// prefixes); a Get of an id stored as another kind finds nothing.
//
// Thread-safe: all methods may be called concurrently.

#ifndef PARAPATH_SERVER_LRU_STORE_H_
#define PARAPATH_SERVER_LRU_STORE_H_

#include <array>
#include <cstddef>
#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <variant>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace parapath {

template <typename... Values>
class LruStore {
 public:
  // What the store holds of one kind, and how many of its entries were
  // evicted so far.
  struct KindStats {
    size_t bytes = 0;
    size_t entries = 0;
    uint64_t evictions = 0;
  };

  explicit LruStore(size_t max_bytes) : max_bytes_(max_bytes) {}

  // Stores `value` under `id` unless it is there already (then it only becomes
  // the most recently used). RESOURCE_EXHAUSTED, naming the scene and the
  // --scene-store-bytes flag, when the value alone is larger than the budget.
  // Evicts the least recently used entries, of any kind, until the store is
  // within its budget.
  template <typename Value>
  [[nodiscard]] absl::Status Put(const std::string& id,
                                 std::shared_ptr<const Value> value) {
    static_assert(KindOf<Value>() < sizeof...(Values), "not a kind of this store");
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
    KindStats& added = kinds_[KindOf<Value>()];
    added.bytes += size;
    ++added.entries;
    EvictOver(nullptr);
    return absl::OkStatus();
  }

  // Counts the bytes of the value stored under `id` again (for a value that
  // grew a cache of its own since it was stored, Scene::GrownEdges), then
  // evicts the least recently used other entries until the store is within
  // its budget (the value itself stays: it was admitted, and is in use).
  // Nothing when `id` is not stored.
  void Recount(const std::string& id) {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = index_.find(id);
    if (it == index_.end()) return;
    Entry& entry = *it->second;
    const size_t size =
        std::visit([](const auto& v) { return v->ByteSize(); }, entry.value) + id.size();
    KindStats& kind = kinds_[entry.value.index()];
    kind.bytes = kind.bytes - entry.bytes + size;
    bytes_ = bytes_ - entry.bytes + size;
    entry.bytes = size;
    EvictOver(&*it->second);
  }

  // The value of kind Value stored under `id`, now the most recently used;
  // null when unknown (or stored as another kind).
  template <typename Value>
  [[nodiscard]] std::shared_ptr<const Value> Get(const std::string& id) {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = index_.find(id);
    if (it == index_.end()) return nullptr;
    const auto* value = std::get_if<std::shared_ptr<const Value>>(&it->second->value);
    if (value == nullptr) return nullptr;
    lru_.splice(lru_.begin(), lru_, it->second);
    return *value;
  }

  // Totals over every kind.
  [[nodiscard]] size_t bytes() const {
    std::lock_guard<std::mutex> lock(mu_);
    return bytes_;
  }
  [[nodiscard]] size_t size() const {
    std::lock_guard<std::mutex> lock(mu_);
    return lru_.size();
  }
  [[nodiscard]] size_t max_bytes() const { return max_bytes_; }

  // The part of kind Value.
  template <typename Value>
  [[nodiscard]] KindStats stats() const {
    static_assert(KindOf<Value>() < sizeof...(Values), "not a kind of this store");
    std::lock_guard<std::mutex> lock(mu_);
    return kinds_[KindOf<Value>()];
  }

 private:
  struct Entry {
    std::string id;
    std::variant<std::shared_ptr<const Values>...> value;
    size_t bytes;
  };

  // Evicts from the least recently used end until the store is within its
  // budget, never `keep`. REQUIRES: mu_ held.
  void EvictOver(const Entry* keep) {
    auto victim = lru_.end();
    while (bytes_ > max_bytes_ && victim != lru_.begin()) {
      --victim;
      if (&*victim == keep) continue;
      KindStats& evicted = kinds_[victim->value.index()];
      evicted.bytes -= victim->bytes;
      --evicted.entries;
      ++evicted.evictions;
      bytes_ -= victim->bytes;
      index_.erase(victim->id);
      victim = lru_.erase(victim);
    }
  }

  // The position of Value in Values... (its variant index).
  template <typename Value>
  static constexpr size_t KindOf() {
    constexpr std::array<bool, sizeof...(Values)> is = {std::is_same_v<Value, Values>...};
    for (size_t i = 0; i < is.size(); ++i) {
      if (is[i]) return i;
    }
    return is.size();
  }

  const size_t max_bytes_;
  mutable std::mutex mu_;
  std::list<Entry> lru_;  // GUARDED_BY(mu_): most recently used first.
  std::unordered_map<std::string, typename std::list<Entry>::iterator>
      index_;                                       // GUARDED_BY(mu_)
  size_t bytes_ = 0;                                // GUARDED_BY(mu_)
  std::array<KindStats, sizeof...(Values)> kinds_;  // GUARDED_BY(mu_)
};

}  // namespace parapath

#endif  // PARAPATH_SERVER_LRU_STORE_H_
