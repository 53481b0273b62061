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
// A scene that ImportMap made from an occupancy grid is stored with its cells
// (StoredScene::grid), so that a plan by its id checks start and goal against
// them; the cells count against the budget too.
//
// Thread-safe: all methods may be called concurrently.

#ifndef PARAPATH_SERVER_SCENE_STORE_H_
#define PARAPATH_SERVER_SCENE_STORE_H_

#include <cstddef>
#include <optional>
#include <string>

#include "absl/strings/str_cat.h"
#include "core/map/occupancy_grid.h"
#include "core/scene.h"
#include "core/scene3.h"
#include "parapath/v1/map.pb.h"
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

// The id of a scene that ImportMap made: SHA-256 over a salt holding the
// cell rule and the grid's deterministic serialization, followed by the
// scene's. So it names the cells as well as the polygons, and differs from
// the id PutScene gives the same polygons (stored without cells).
[[nodiscard]] inline std::string MapSceneId(const v1::Scene& scene,
                                            const v1::OccupancyGrid& grid,
                                            const CellRule& rule) {
  std::string cells;
  grid.SerializePartialToString(&cells);  // Deterministic: no map fields.
  // The grid's length first, so that the salt and the scene cannot run into
  // each other.
  const std::string salt =
      absl::StrCat("parapath.v1.ImportMap occupied_threshold=", rule.occupied_threshold,
                   " unknown_is_blocked=", rule.unknown_is_blocked ? 1 : 0,
                   " grid_bytes=", cells.size(), "\n", cells);
  return ContentId(salt, scene);
}

// What the store keeps of a 2D scene.
struct StoredScene {
  Scene scene;
  // The cells, for a scene that ImportMap made; unset for PutScene's.
  std::optional<OccupancyGrid> grid;
  // Which of `grid`'s cells are blocked.
  CellRule rule;

  [[nodiscard]] size_t ByteSize() const {
    return scene.ByteSize() + (grid.has_value() ? grid->ByteSize() : 0);
  }
};

using SceneStore = LruStore<StoredScene, Scene3>;

}  // namespace parapath

#endif  // PARAPATH_SERVER_SCENE_STORE_H_
