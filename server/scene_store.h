// The server's store of 2D and 3D scenes, content-addressed and bounded in
// bytes: one least-recently-used store (lru_store.h) for both kinds, so that
// --scene-store-bytes bounds them together.
//
// PutScene validates a scene once, builds its flat edge arrays once, and keeps
// them here under an id that depends only on the scene's content (SceneId), so
// that every replica gives the same scene the same id and a client can send
// the id to any of them (an unknown id is NOT_FOUND, and the client resends the
// scene). PutScene3 does the same for a Scene3 (its flattened triangles and
// BVH) under Scene3Id (scene3_store.h). When the stored bytes exceed the
// budget, the least recently used scenes, 2D or 3D, are evicted.
//
// Thread-safe: all methods may be called concurrently.

#ifndef PARAPATH_SERVER_SCENE_STORE_H_
#define PARAPATH_SERVER_SCENE_STORE_H_

#include <string>

#include "core/scene.h"
#include "core/scene3.h"
#include "parapath/v1/scene.pb.h"
#include "proto/content_id.h"
#include "server/lru_store.h"
#include "server/scene3_store.h"

namespace parapath {

// "sha256:" and the 64 hex digits of SHA-256 over the scene's deterministic
// binary serialization.
[[nodiscard]] inline std::string SceneId(const v1::Scene& scene) {
  return ContentId("", scene);
}

using SceneStore = LruStore<Scene, Scene3>;

}  // namespace parapath

#endif  // PARAPATH_SERVER_SCENE_STORE_H_
