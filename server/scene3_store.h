// The content id of a 3D scene in the server's scene store (SceneStore,
// scene_store.h, which holds 2D and 3D scenes under one byte budget): a
// stored Scene3 keeps its flattened triangles and BVH, so queries by id skip
// the preprocessing.
//
// A pure function; thread-safe.

#ifndef PARAPATH_SERVER_SCENE3_STORE_H_
#define PARAPATH_SERVER_SCENE3_STORE_H_

#include <string>

#include "parapath/v1/scene3.pb.h"
#include "proto/content_id.h"

namespace parapath {

// "sha256:" and the 64 hex digits of SHA-256 over "Scene3:" followed by the
// scene's deterministic binary serialization (so that no 2D scene id equals
// a 3D one).
[[nodiscard]] inline std::string Scene3Id(const v1::Scene3& scene) {
  return ContentId("Scene3:", scene);
}

}  // namespace parapath

#endif  // PARAPATH_SERVER_SCENE3_STORE_H_
