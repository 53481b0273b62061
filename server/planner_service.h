// The parapath.v1.PlannerService service on gRPC's callback API.
//
// Each call is first authenticated (when the server has a token file: a
// missing or wrong bearer token is UNAUTHENTICATED, before it takes a place),
// then admitted against max_concurrent_calls (RESOURCE_EXHAUSTED
// beyond it), then its work runs on the call pool (calls wait in its queue,
// never rejected for want of a thread) and maps slices on the mapper pool that
// every call shares. The call's deadline and cancellation reach the mapper as
// a StopToken, so a call stops promptly and no work goes on after the caller
// is gone. Every call ends with one log line and one metrics record.
//
// The service only adapts: it converts with proto/convert.h, calls core, and
// converts back.
//
// Thread-safe; gRPC calls the handlers from many threads. The pools, store and
// metrics must outlive the service.

#ifndef PARAPATH_SERVER_PLANNER_SERVICE_H_
#define PARAPATH_SERVER_PLANNER_SERVICE_H_

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <unordered_set>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/thread_pool.h"
#include "grpcpp/grpcpp.h"
#include "parapath/v1/planner.grpc.pb.h"
#include "proto/convert.h"
#include "proto/convert3.h"
#include "server/auth.h"
#include "server/metrics.h"
#include "server/scene_store.h"
#include "server/server.h"

namespace parapath {

class PlannerService final : public v1::PlannerService::CallbackService {
 public:
  // `tokens` (may be nullptr: no authentication) must outlive the service.
  PlannerService(const ServerConfig& config, ThreadPool* mapper_pool,
                 ThreadPool* call_pool, SceneStore* store, Metrics* metrics,
                 const BearerTokens* tokens = nullptr);

  grpc::ServerUnaryReactor* PlanPath(grpc::CallbackServerContext* context,
                                     const v1::PlanPathRequest* request,
                                     v1::PlanPathResponse* response) override;
  grpc::ServerUnaryReactor* ComputeCps(grpc::CallbackServerContext* context,
                                       const v1::ComputeCpsRequest* request,
                                       v1::ComputeCpsResponse* response) override;
  grpc::ServerWriteReactor<v1::StreamCpsResponse>* StreamCps(
      grpc::CallbackServerContext* context, const v1::StreamCpsRequest* request) override;
  grpc::ServerUnaryReactor* PutScene(grpc::CallbackServerContext* context,
                                     const v1::PutSceneRequest* request,
                                     v1::PutSceneResponse* response) override;
  grpc::ServerWriteReactor<v1::PlanBatchResponse>* PlanBatch(
      grpc::CallbackServerContext* context, const v1::PlanBatchRequest* request) override;
  // Imports an occupancy-grid map (proto/convert_map.h) and stores its scene
  // with the cells, so that plans by its id check start and goal against
  // them. --max-map-cells bounds the grid, --max-edges the scene.
  grpc::ServerUnaryReactor* ImportMap(grpc::CallbackServerContext* context,
                                      const v1::ImportMapRequest* request,
                                      v1::ImportMapResponse* response) override;

  // 3D calls (plan3.proto), with the same admission, stop token, logging and
  // metrics. Stored 3D scenes share the 2D scenes' store and its one byte
  // budget (--scene-store-bytes); --max-edges also bounds a 3D scene's
  // triangles and --max-slices its theta_slices. Their log lines and records
  // count triangles as edges= and phi x theta slices as slices=.
  grpc::ServerUnaryReactor* PlanPath3(grpc::CallbackServerContext* context,
                                      const v1::PlanPath3Request* request,
                                      v1::PlanPath3Response* response) override;
  grpc::ServerUnaryReactor* ComputeCps3(grpc::CallbackServerContext* context,
                                        const v1::ComputeCps3Request* request,
                                        v1::ComputeCps3Response* response) override;
  grpc::ServerUnaryReactor* PutScene3(grpc::CallbackServerContext* context,
                                      const v1::PutScene3Request* request,
                                      v1::PutScene3Response* response) override;
  grpc::ServerWriteReactor<v1::PlanBatch3Response>* PlanBatch3(
      grpc::CallbackServerContext* context,
      const v1::PlanBatch3Request* request) override;

  // Calls admitted and not finished (counted against max_concurrent_calls).
  [[nodiscard]] int inflight() const { return inflight_.load(std::memory_order_relaxed); }
  // Calls admitted whose status gRPC has not yet sent; a drain waits for 0.
  [[nodiscard]] int unfinished() const {
    return unfinished_.load(std::memory_order_acquire);
  }

  // What a call did, for its log line and metrics.
  struct CallRecord {
    const char* method = "";
    std::string request_id;
    size_t edges = 0;
    uint32_t slices = 0;
    size_t queries = 0;
  };

  // From now on, new calls are refused with UNAVAILABLE; calls in flight go
  // on. For a drain: then wait for unfinished() to reach 0.
  void BeginDrain();
  // Stops every admitted call (through its stop token), and any admitted
  // later; each ends UNAVAILABLE instead of CANCELLED. For the end of a
  // drain's grace, after BeginDrain; then wait for unfinished() to reach 0.
  void AbortAdmitted();
  [[nodiscard]] bool aborting() const {
    return aborting_.load(std::memory_order_acquire);
  }

  // Internal: used by the per-call reactors. Authenticates a call, given the
  // value of its `authorization` metadata (nullptr when absent): OK when the
  // server asks no token, else BearerTokens::Check.
  [[nodiscard]] absl::Status Authenticate(const std::string* authorization) const;
  // Whether calls need a bearer token.
  [[nodiscard]] bool authenticates() const { return tokens_ != nullptr; }
  // Admits a call, or says why not (UNAVAILABLE while draining,
  // RESOURCE_EXHAUSTED over the limit). `cancel` is the call's stop flag,
  // which AbortAdmitted sets; it must stay valid until Leave(cancel).
  [[nodiscard]] absl::Status Admit(std::atomic<bool>* cancel);
  // An admitted call is done: gRPC has sent its status.
  void Leave(std::atomic<bool>* cancel);
  // Logs and records a finished call; frees its place when it was `admitted`.
  void Record(const CallRecord& record, const absl::Status& status, double seconds,
              bool admitted);
  // Request: PlanPathRequest, ComputeCpsRequest or StreamCpsRequest.
  template <typename Request>
  [[nodiscard]] absl::StatusOr<PlanQuery> ResolveQuery(const Request& request,
                                                       CallRecord* record);
  // `robot_radius`: the batch's (GrowStored).
  [[nodiscard]] absl::StatusOr<std::shared_ptr<const StoredScene>> ResolveScene(
      const v1::PlanBatchRequest& request, double robot_radius);
  // Request: PlanPath3Request or ComputeCps3Request.
  template <typename Request>
  [[nodiscard]] absl::StatusOr<PlanQuery3> ResolveQuery3(const Request& request,
                                                         CallRecord* record);
  [[nodiscard]] absl::StatusOr<std::shared_ptr<const Scene3>> ResolveScene(
      const v1::PlanBatch3Request& request, double robot_radius);
  // A stored 2D scene keeps its edges grown by the last robot radius asked
  // (Scene::GrownEdges): grows them for `robot_radius` (> 0) now, before the
  // plan, and recounts the scene in the store, so that its byte budget holds
  // what the scene keeps.
  void GrowStored(const std::string& id, const StoredScene& stored, double robot_radius);
  // RESOURCE_EXHAUSTED naming options.theta_slices and --max-slices when
  // theta_slices is over this server's limit.
  [[nodiscard]] absl::Status CheckSliceLimit(uint32_t theta_slices) const;
  [[nodiscard]] const ServerConfig& config() const { return config_; }
  [[nodiscard]] ThreadPool* mapper_pool() const { return mapper_pool_; }
  [[nodiscard]] ThreadPool* call_pool() const { return call_pool_; }
  [[nodiscard]] SceneStore* store() const { return store_; }

 private:
  // Constant after construction.
  const ServerConfig config_;
  ThreadPool* const mapper_pool_;
  ThreadPool* const call_pool_;
  SceneStore* const store_;
  Metrics* const metrics_;
  const BearerTokens* const tokens_;

  std::atomic<int> inflight_{0};
  std::atomic<int> unfinished_{0};
  std::atomic<bool> draining_{false};
  std::atomic<bool> aborting_{false};
  std::mutex admitted_mu_;
  // The stop flags of the admitted calls.
  std::unordered_set<std::atomic<bool>*> admitted_;  // GUARDED_BY(admitted_mu_)
};

}  // namespace parapath

#endif  // PARAPATH_SERVER_PLANNER_SERVICE_H_
