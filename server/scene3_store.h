// The server's store of 3D scenes, content-addressed and bounded in bytes,
// as SceneStore (scene_store.h) is for 2D scenes: a stored Scene3 keeps its
// flattened triangles and BVH, so queries by id skip the preprocessing.
//
// Thread-safe: all methods may be called concurrently.

#ifndef PARAPATH_SERVER_SCENE3_STORE_H_
#define PARAPATH_SERVER_SCENE3_STORE_H_

#include <string>

#include "core/scene3.h"
#include "parapath/v1/scene3.pb.h"
#include "proto/content_id.h"
#include "server/lru_store.h"

namespace parapath {

// "sha256:" and the 64 hex digits of SHA-256 over "Scene3:" followed by the
// scene's deterministic binary serialization (so that no 2D scene id equals
// a 3D one).
[[nodiscard]] inline std::string Scene3Id(const v1::Scene3& scene) {
  return ContentId("Scene3:", scene);
}

using Scene3Store = LruStore<Scene3>;

}  // namespace parapath

#endif  // PARAPATH_SERVER_SCENE3_STORE_H_
