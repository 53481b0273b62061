// For tests and benchmarks: one of OMPL's planar worlds from the shared scenes
// (../shared/scenes/ompl: NAME.scene.json, NAME.request.json for the world's
// own problem, NAME.queries.json for 40 random free query pairs).

#ifndef PARAPATH_TESTS_OMPL_WORLD_H_
#define PARAPATH_TESTS_OMPL_WORLD_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/planner.h"
#include "core/scene.h"
#include "core/status_macros.h"
#include "parapath/v1/plan.pb.h"
#include "parapath/v1/queries.pb.h"
#include "proto/convert.h"
#include "proto/json.h"

namespace parapath::worlds {

struct OmplWorld {
  std::string name;
  Scene scene;
  Endpoints own;                   // The world's own start and goal.
  std::vector<Endpoints> queries;  // The shared random queries.
};

// The planar worlds of ../shared/scenes/ompl.
inline constexpr const char* kOmplWorlds[] = {"BugTrap", "Maze", "RandomPolygons",
                                              "UniqueSolutionMaze"};

[[nodiscard]] inline std::string OmplDir() {
  return std::string(PARAPATH_SHARED_SCENES) + "/ompl";
}

[[nodiscard]] inline absl::StatusOr<OmplWorld> LoadOmplWorld(const std::string& name) {
  const std::string prefix = OmplDir() + "/" + name;
  v1::Scene scene_proto;
  RETURN_IF_ERROR(ReadJsonFile(prefix + ".scene.json", &scene_proto));
  ASSIGN_OR_RETURN(Scene scene, SceneFromProto(scene_proto));
  v1::PlanPathRequest own;
  RETURN_IF_ERROR(ReadJsonFile(prefix + ".request.json", &own));
  v1::QuerySet set;
  RETURN_IF_ERROR(ReadJsonFile(prefix + ".queries.json", &set));
  OmplWorld w{name, std::move(scene), {}, {}};
  const PlanOptions options;
  v1::Query own_query;
  *own_query.mutable_start() = own.start();
  *own_query.mutable_goal() = own.goal();
  ASSIGN_OR_RETURN(w.own, QueryFromProto(own_query, w.scene, options, "request"));
  for (int i = 0; i < set.queries_size(); ++i) {
    ASSIGN_OR_RETURN(Endpoints q, QueryFromProto(set.queries(i), w.scene, options,
                                                 "queries[" + std::to_string(i) + "]"));
    w.queries.push_back(q);
  }
  return w;
}

}  // namespace parapath::worlds

#endif  // PARAPATH_TESTS_OMPL_WORLD_H_
