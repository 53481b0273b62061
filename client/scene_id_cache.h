// SceneIdCache: which stored-scene id (PutSceneResponse.scene_id) a server
// gave for a scene, so that a client uploads a scene once and then refers to
// it by id (docs/design.md section 2, "Scenes can be sent inline or stored once").
//
// A scene is keyed by its content id, the SHA-256 of its deterministic binary
// serialization (KeyOf: proto/content_id.h, as the server's SceneId), so equal scenes
// share an entry whatever message object holds them, and an entry costs a few hundred
// bytes however large the scene is. The cache keeps at most max_entries entries and drops
// the least recently used one when full. An id in the cache is a hint, not a promise: the
// server may have evicted the scene, or another replica may answer, and PlannerClient
// then uploads the scene again (planner_client.h).
//
// Thread-safe: one cache may be shared by several PlannerClients and threads
// (pass it in ClientOptions::scene_cache).

#ifndef PARAPATH_CLIENT_SCENE_ID_CACHE_H_
#define PARAPATH_CLIENT_SCENE_ID_CACHE_H_

#include <cstddef>
#include <list>
#include <mutex>
#include <optional>
#include <string>
#include <utility>

#include "absl/base/thread_annotations.h"
#include "absl/container/flat_hash_map.h"
#include "parapath/v1/scene.pb.h"

namespace parapath {

class SceneIdCache {
 public:
  // The 32 bytes of a SHA-256 digest.
  using Key = std::string;

  inline static constexpr size_t kDefaultMaxEntries = 1024;

  // REQUIRES: max_entries > 0.
  explicit SceneIdCache(size_t max_entries = kDefaultMaxEntries);

  SceneIdCache(const SceneIdCache&) = delete;
  SceneIdCache& operator=(const SceneIdCache&) = delete;

  // SHA-256 of the scene's deterministic serialization: equal scenes (field
  // by field, bit for bit in every coordinate) have equal keys.
  [[nodiscard]] static Key KeyOf(const v1::Scene& scene);

  // The id stored for `key`, if any; marks the entry as recently used.
  [[nodiscard]] std::optional<std::string> Find(const Key& key);

  // Stores (or replaces) the id for `key`, dropping the least recently used
  // entry when the cache is full.
  void Insert(const Key& key, std::string scene_id);

  // Forgets `key` (no-op when absent).
  void Erase(const Key& key);

  [[nodiscard]] size_t size() const;
  [[nodiscard]] size_t max_entries() const { return max_entries_; }

 private:
  // Most recently used first: (key, scene id).
  using Entries = std::list<std::pair<Key, std::string>>;

  // Constant after construction.
  const size_t max_entries_;

  // A std::mutex (pthreads) rather than absl::Mutex: ThreadSanitizer sees
  // its locking, and Debian's Abseil is not built for TSan.
  mutable std::mutex mutex_;
  Entries entries_;                                    // GUARDED_BY(mutex_)
  absl::flat_hash_map<Key, Entries::iterator> index_;  // GUARDED_BY(mutex_)
};

}  // namespace parapath

#endif  // PARAPATH_CLIENT_SCENE_ID_CACHE_H_
