// FakePlanner: a scriptable parapath.v1.PlannerService for the client's unit tests,
// served in-process on 127.0.0.1 port 0. It plans nothing: PlanPath echoes
// the request's start and goal in a FOUND path, ComputeCps and StreamCps
// return `grid` (StreamCps in `chunk_sizes` chunks, the frame in the last
// one), and every call is counted, with how its scene came (inline or by id).
//
// Scenes are stored by PutScene under "id-N"; a scene_id that is not stored is
// NOT_FOUND, as on the real server. Knobs: forget() drops every stored scene
// (an eviction, or another replica), store_nothing makes PutScene answer
// without storing (a balancer that sent the upload elsewhere), and `error`
// makes every call but PutScene fail with that status (put_error: PutScene).
//
// Thread-safe: the counters and knobs are guarded by one mutex.

#ifndef PARAPATH_TESTS_UNIT_CLIENT_FAKE_PLANNER_H_
#define PARAPATH_TESTS_UNIT_CLIENT_FAKE_PLANNER_H_

#include <memory>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/container/flat_hash_map.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "grpcpp/server.h"
#include "grpcpp/support/status.h"
#include "parapath/v1/planner.grpc.pb.h"

namespace parapath::testing_fake {

struct CallCounts {
  int put_scene = 0;
  int by_id = 0;         // Calls (not PutScene) that named a scene_id.
  int inline_scene = 0;  // Calls (not PutScene) with the scene inline.
  int not_found = 0;     // Calls answered NOT_FOUND.
};

class FakePlanner final : public v1::PlannerService::Service {
 public:
  FakePlanner();
  ~FakePlanner() override;

  // "127.0.0.1:PORT".
  [[nodiscard]] std::string target() const { return target_; }

  [[nodiscard]] CallCounts counts() const;
  void forget();
  void set_store_nothing(bool value);
  void set_error(grpc::Status status);
  void set_put_error(grpc::Status status);
  // PlanPath waits this long before answering.
  void set_delay(absl::Duration delay);
  // The CPS that ComputeCps and StreamCps return, and StreamCps's chunks.
  void set_grid(v1::CpsGrid grid, std::vector<int> chunk_sizes);
  // StreamCps sends its chunks in this order of chunk index (default 0, 1, ..).
  void set_chunk_order(std::vector<int> order);
  // PlanBatch answers with these indices instead of 0, 1, ... (a broken
  // server); empty: the default.
  void set_batch_indices(std::vector<uint32_t> indices);

  grpc::Status PlanPath(grpc::ServerContext* context, const v1::PlanPathRequest* request,
                        v1::PlanPathResponse* response) override;
  grpc::Status ComputeCps(grpc::ServerContext* context,
                          const v1::ComputeCpsRequest* request,
                          v1::ComputeCpsResponse* response) override;
  grpc::Status StreamCps(grpc::ServerContext* context,
                         const v1::StreamCpsRequest* request,
                         grpc::ServerWriter<v1::StreamCpsResponse>* writer) override;
  grpc::Status PutScene(grpc::ServerContext* context, const v1::PutSceneRequest* request,
                        v1::PutSceneResponse* response) override;
  grpc::Status PlanBatch(grpc::ServerContext* context,
                         const v1::PlanBatchRequest* request,
                         grpc::ServerWriter<v1::PlanBatchResponse>* writer) override;

 private:
  // OK when the call may go on: counts how the scene came and checks an id.
  template <typename Request>
  grpc::Status Admit(const Request& request);

  std::unique_ptr<grpc::Server> server_;
  std::string target_;

  mutable absl::Mutex mutex_;
  CallCounts counts_ ABSL_GUARDED_BY(mutex_);
  absl::flat_hash_map<std::string, v1::Scene> stored_ ABSL_GUARDED_BY(mutex_);
  int next_id_ ABSL_GUARDED_BY(mutex_) = 0;
  bool store_nothing_ ABSL_GUARDED_BY(mutex_) = false;
  grpc::Status error_ ABSL_GUARDED_BY(mutex_);
  grpc::Status put_error_ ABSL_GUARDED_BY(mutex_);
  absl::Duration delay_ ABSL_GUARDED_BY(mutex_);
  v1::CpsGrid grid_ ABSL_GUARDED_BY(mutex_);
  std::vector<int> chunk_sizes_ ABSL_GUARDED_BY(mutex_);
  std::vector<int> chunk_order_ ABSL_GUARDED_BY(mutex_);
  std::vector<uint32_t> batch_indices_ ABSL_GUARDED_BY(mutex_);
};

}  // namespace parapath::testing_fake

#endif  // PARAPATH_TESTS_UNIT_CLIENT_FAKE_PLANNER_H_
