// The server's store of 3D scenes, content-addressed and bounded in bytes,
// as SceneStore (scene_store.h) is for 2D scenes: a stored Scene3 keeps its
// flattened triangles and BVH, so queries by id skip the preprocessing.
//
// Thread-safe: all methods may be called concurrently.

#ifndef PARAPATH_SERVER_SCENE3_STORE_H_
#define PARAPATH_SERVER_SCENE3_STORE_H_

#include <cstddef>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

#include "absl/status/status.h"
#include "core/scene3.h"
#include "parapath/v1/scene3.pb.h"

namespace parapath {

// "sha256:" and the 64 hex digits of SHA-256 over "Scene3:" followed by the
// scene's deterministic binary serialization (so that no 2D scene id equals
// a 3D one).
[[nodiscard]] std::string Scene3Id(const v1::Scene3& scene);

class Scene3Store {
 public:
  explicit Scene3Store(size_t max_bytes) : max_bytes_(max_bytes) {}

  // Stores `scene` under `id` unless it is there (then it becomes the most
  // recently used). RESOURCE_EXHAUSTED when it alone exceeds the budget.
  [[nodiscard]] absl::Status Put(const std::string& id,
                                 std::shared_ptr<const Scene3> scene);
  // The scene under `id`, now the most recently used; null when unknown.
  [[nodiscard]] std::shared_ptr<const Scene3> Get(const std::string& id);

 private:
  struct Entry {
    std::string id;
    std::shared_ptr<const Scene3> scene;
    size_t bytes;
  };

  const size_t max_bytes_;
  std::mutex mu_;
  std::list<Entry> lru_;  // GUARDED_BY(mu_): most recently used first.
  std::unordered_map<std::string, std::list<Entry>::iterator> index_;  // GUARDED_BY(mu_)
  size_t bytes_ = 0;                                                   // GUARDED_BY(mu_)
};

}  // namespace parapath

#endif  // PARAPATH_SERVER_SCENE3_STORE_H_
