// The server's store of scenes, content-addressed and bounded in bytes.
//
// PutScene validates a scene once, builds its flat edge arrays once, and keeps
// them here under an id that depends only on the scene's content (SceneId), so
// that every replica gives the same scene the same id and a client can send
// the id to any of them (an unknown id is NOT_FOUND, and the client resends the
// scene). When the stored bytes exceed the budget, the least recently used
// scenes are evicted.
//
// Thread-safe: all methods may be called concurrently.

#ifndef PARAPATH_SERVER_SCENE_STORE_H_
#define PARAPATH_SERVER_SCENE_STORE_H_

#include <cstddef>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

#include "absl/status/status.h"
#include "core/scene.h"
#include "parapath/v1/scene.pb.h"

namespace parapath {

// "sha256:" and the 64 hex digits of SHA-256 over the scene's deterministic
// binary serialization.
[[nodiscard]] std::string SceneId(const v1::Scene& scene);

class SceneStore {
 public:
  explicit SceneStore(size_t max_bytes) : max_bytes_(max_bytes) {}

  // Stores `scene` under `id` unless it is there already (then it only becomes
  // the most recently used). RESOURCE_EXHAUSTED when the scene alone is larger
  // than the whole budget.
  [[nodiscard]] absl::Status Put(const std::string& id,
                                 std::shared_ptr<const Scene> scene);

  // The scene stored under `id`, now the most recently used; null when unknown.
  [[nodiscard]] std::shared_ptr<const Scene> Get(const std::string& id);

  [[nodiscard]] size_t bytes() const;
  [[nodiscard]] size_t size() const;
  [[nodiscard]] size_t max_bytes() const { return max_bytes_; }

 private:
  struct Entry {
    std::string id;
    std::shared_ptr<const Scene> scene;
    size_t bytes;
  };

  const size_t max_bytes_;
  mutable std::mutex mu_;
  std::list<Entry> lru_;  // GUARDED_BY(mu_): most recently used first.
  std::unordered_map<std::string, std::list<Entry>::iterator> index_;  // GUARDED_BY(mu_)
  size_t bytes_ = 0;                                                   // GUARDED_BY(mu_)
};

}  // namespace parapath

#endif  // PARAPATH_SERVER_SCENE_STORE_H_
