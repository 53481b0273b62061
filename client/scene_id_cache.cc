#include "client/scene_id_cache.h"

#include <cassert>
#include <cstdint>
#include <mutex>

#include "proto/content_id.h"

namespace parapath {

SceneIdCache::SceneIdCache(size_t max_entries) : max_entries_(max_entries) {
  assert(max_entries_ > 0);
}

SceneIdCache::Key SceneIdCache::KeyOf(const v1::Scene& scene) {
  return ContentId("", scene);
}

std::optional<std::string> SceneIdCache::Find(const Key& key) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = index_.find(key);
  if (it == index_.end()) return std::nullopt;
  entries_.splice(entries_.begin(), entries_, it->second);  // Most recent first.
  return it->second->second;
}

void SceneIdCache::Insert(const Key& key, std::string scene_id) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (const auto it = index_.find(key); it != index_.end()) {
    it->second->second = std::move(scene_id);
    entries_.splice(entries_.begin(), entries_, it->second);
    return;
  }
  if (entries_.size() >= max_entries_) {
    index_.erase(entries_.back().first);
    entries_.pop_back();
  }
  entries_.emplace_front(key, std::move(scene_id));
  index_.emplace(key, entries_.begin());
}

void SceneIdCache::Erase(const Key& key) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = index_.find(key);
  if (it == index_.end()) return;
  entries_.erase(it->second);
  index_.erase(it);
}

size_t SceneIdCache::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return entries_.size();
}

}  // namespace parapath
