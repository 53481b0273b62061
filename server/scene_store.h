// The server's store of scenes, content-addressed and bounded in bytes.
//
// PutScene validates a scene once, builds its flat edge arrays once, and keeps
// them here under an id that depends only on the scene's content (SceneId), so
// that every replica gives the same scene the same id and a client can send
// the id to any of them (an unknown id is NOT_FOUND, and the client resends the
// scene). When the stored bytes exceed the budget, the least recently used
// scenes are evicted (lru_store.h).
//
// Thread-safe: all methods may be called concurrently.

#ifndef PARAPATH_SERVER_SCENE_STORE_H_
#define PARAPATH_SERVER_SCENE_STORE_H_

#include <string>

#include "core/scene.h"
#include "parapath/v1/scene.pb.h"
#include "proto/content_id.h"
#include "server/lru_store.h"

namespace parapath {

// "sha256:" and the 64 hex digits of SHA-256 over the scene's deterministic
// binary serialization.
[[nodiscard]] inline std::string SceneId(const v1::Scene& scene) {
  return ContentId("", scene);
}

using SceneStore = LruStore<Scene>;

}  // namespace parapath

#endif  // PARAPATH_SERVER_SCENE_STORE_H_
