#include "client/cli/map_backend.h"

#include <chrono>
#include <map>
#include <optional>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/planner.h"
#include "core/status_macros.h"
#include "core/thread_pool.h"
#include "proto/convert.h"
#include "proto/convert_map.h"

namespace parapath::cli {
namespace {

class EmbeddedMapBackend final : public MapBackend {
 public:
  explicit EmbeddedMapBackend(int num_threads) : pool_(num_threads) {}

  absl::StatusOr<v1::ImportMapResponse> ImportMap(
      const v1::ImportMapRequest& request) override {
    const auto start = std::chrono::steady_clock::now();
    ASSIGN_OR_RETURN(MapGrid grid, MapGridFromProto(request));
    ASSIGN_OR_RETURN(ImportedMap map, ImportMapScene(std::move(grid)));
    map.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    v1::ImportMapResponse response;
    response.set_scene_id(absl::StrCat("local:", maps_.size() + 1));
    *response.mutable_stats() = ToProto(map);
    if (request.include_scene()) *response.mutable_scene() = ToProto(map.scene);
    response.set_stored_bytes(map.ByteSize());
    maps_[response.scene_id()] = std::make_shared<const ImportedMap>(std::move(map));
    return response;
  }

  absl::StatusOr<v1::PlanPathResponse> Plan(const v1::PlanPathRequest& request) override {
    ASSIGN_OR_RETURN(PlanQuery query, PlanQueryFromProto(request));
    auto it = maps_.find(query.scene_id);
    if (query.scene != nullptr || it == maps_.end()) {
      return absl::InvalidArgumentError(
          "scene_id: not a map imported by this command (embedded mode plans only on "
          "the map it imported)");
    }
    const std::shared_ptr<const ImportedMap>& map = it->second;
    RETURN_IF_ERROR(CheckEndpointCell(map->grid, map->rule, query.start, "start"));
    RETURN_IF_ERROR(CheckEndpointCell(map->grid, map->rule, query.goal, "goal"));
    RETURN_IF_ERROR(AttachScene(std::shared_ptr<const Scene>(map, &map->scene), &query));
    ASSIGN_OR_RETURN(PlanResult result,
                     parapath::Plan(*query.scene, query.start, query.goal,
                                    query.options.plan, &pool_));
    return ToProto(result, query.options);
  }

 private:
  ThreadPool pool_;
  std::map<std::string, std::shared_ptr<const ImportedMap>> maps_;
};

class ServerMapBackend final : public MapBackend {
 public:
  ServerMapBackend(PlannerClient* client, std::string target)
      : client_(client), target_(std::move(target)) {}

  absl::StatusOr<v1::ImportMapResponse> ImportMap(
      const v1::ImportMapRequest& request) override {
    absl::StatusOr<v1::ImportMapResponse> response = client_->ImportMap(request);
    if (!response.ok()) return Explain(response.status());
    last_import_ = request;
    last_import_->set_include_scene(false);
    last_id_ = response->scene_id();
    return response;
  }

  absl::StatusOr<v1::PlanPathResponse> Plan(const v1::PlanPathRequest& request) override {
    absl::StatusOr<v1::PlanPathResponse> response = client_->PlanPath(request);
    if (response.status().code() == absl::StatusCode::kNotFound &&
        last_import_.has_value() && request.scene_id() == last_id_) {
      // Another replica, or an evicted map: import it again, then retry once.
      absl::StatusOr<v1::ImportMapResponse> again = client_->ImportMap(*last_import_);
      if (!again.ok()) return Explain(again.status());
      v1::PlanPathRequest retry = request;
      retry.set_scene_id(again->scene_id());
      response = client_->PlanPath(retry);
    }
    if (!response.ok()) return Explain(response.status());
    return response;
  }

 private:
  absl::Status Explain(const absl::Status& status) const {
    if (status.code() != absl::StatusCode::kUnavailable) return status;
    return absl::UnavailableError(
        absl::StrCat("cannot reach server at ", target_, ": ", status.message()));
  }

  PlannerClient* const client_;
  const std::string target_;
  std::optional<v1::ImportMapRequest> last_import_;
  std::string last_id_;
};

}  // namespace

std::unique_ptr<MapBackend> MakeEmbeddedMapBackend(int num_threads) {
  return std::make_unique<EmbeddedMapBackend>(num_threads);
}

std::unique_ptr<MapBackend> MakeServerMapBackend(PlannerClient* client,
                                                 std::string target) {
  return std::make_unique<ServerMapBackend>(client, std::move(target));
}

}  // namespace parapath::cli
