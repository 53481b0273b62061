// What answers `parapath plan --map`: "import this map" and "plan on the map
// just imported", in parapath.v1 messages, so that the subcommand runs the
// same code in-process (MakeEmbeddedMapBackend) and against a server
// (MakeServerMapBackend: ImportMap, then PlanPath by the returned scene_id).
//
// Both answer as the server does: the map is converted by proto/convert_map.h,
// and a start or goal in a cell that is not free is INVALID_ARGUMENT naming
// the cell and why ("start: (1.25, 3.5) is in cell (row 70, col 25),
// occupied (100 >= 65)"), before the polygons are looked at.
//
// Thread-compatible: one backend serves one command at a time.

#ifndef PARAPATH_CLIENT_CLI_MAP_BACKEND_H_
#define PARAPATH_CLIENT_CLI_MAP_BACKEND_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "client/planner_client.h"
#include "parapath/v1/map.pb.h"
#include "parapath/v1/plan.pb.h"

namespace parapath::cli {

class MapBackend {
 public:
  virtual ~MapBackend() = default;

  // Imports a map and keeps it for Plan; the response's scene_id names it
  // (the scene too when request.include_scene).
  [[nodiscard]] virtual absl::StatusOr<v1::ImportMapResponse> ImportMap(
      const v1::ImportMapRequest& request) = 0;

  // Plans a request whose scene_id came from ImportMap.
  [[nodiscard]] virtual absl::StatusOr<v1::PlanPathResponse> Plan(
      const v1::PlanPathRequest& request) = 0;
};

// In this process, on a pool of `num_threads` threads, without limits beyond
// core's defaults. Its scene ids are "local:N".
[[nodiscard]] std::unique_ptr<MapBackend> MakeEmbeddedMapBackend(int num_threads);

// Through `client` (which must outlive the backend) to the server at
// `target` (named in UNAVAILABLE messages). A Plan answered NOT_FOUND (a
// replica that never saw the map, or evicted it) imports the last map again
// and retries once.
[[nodiscard]] std::unique_ptr<MapBackend> MakeServerMapBackend(PlannerClient* client,
                                                               std::string target);

}  // namespace parapath::cli

#endif  // PARAPATH_CLIENT_CLI_MAP_BACKEND_H_
