#include "client/scene_id_cache.h"

#include <openssl/evp.h>

#include <cassert>
#include <cstdint>

#include "google/protobuf/io/coded_stream.h"
#include "google/protobuf/io/zero_copy_stream_impl_lite.h"

namespace parapath {

SceneIdCache::SceneIdCache(size_t max_entries) : max_entries_(max_entries) {
  assert(max_entries_ > 0);
}

SceneIdCache::Key SceneIdCache::KeyOf(const v1::Scene& scene) {
  std::string bytes;
  {
    google::protobuf::io::StringOutputStream stream(&bytes);
    google::protobuf::io::CodedOutputStream coded(&stream);
    coded.SetSerializationDeterministic(true);
    scene.SerializeToCodedStream(&coded);  // Computes the sizes it needs.
  }                                        // The stream flushes into `bytes` here.
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int digest_size = 0;
  const int ok =
      EVP_Digest(bytes.data(), bytes.size(), digest, &digest_size, EVP_sha256(), nullptr);
  assert(ok == 1 && digest_size == 32);
  static_cast<void>(ok);
  return Key(reinterpret_cast<const char*>(digest), digest_size);
}

std::optional<std::string> SceneIdCache::Find(const Key& key) {
  absl::MutexLock lock(&mutex_);
  const auto it = index_.find(key);
  if (it == index_.end()) return std::nullopt;
  entries_.splice(entries_.begin(), entries_, it->second);  // Most recent first.
  return it->second->second;
}

void SceneIdCache::Insert(const Key& key, std::string scene_id) {
  absl::MutexLock lock(&mutex_);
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
  absl::MutexLock lock(&mutex_);
  const auto it = index_.find(key);
  if (it == index_.end()) return;
  entries_.erase(it->second);
  index_.erase(it);
}

size_t SceneIdCache::size() const {
  absl::MutexLock lock(&mutex_);
  return entries_.size();
}

}  // namespace parapath
