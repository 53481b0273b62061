#include "tests/unit/client/fake_planner.h"

#include <cstdint>
#include <numeric>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "grpcpp/security/server_credentials.h"
#include "grpcpp/server_builder.h"

namespace parapath::testing_fake {

FakePlanner::FakePlanner() {
  grpc::ServerBuilder builder;
  int port = 0;
  builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port);
  builder.RegisterService(this);
  server_ = builder.BuildAndStart();
  target_ = absl::StrCat("127.0.0.1:", port);
}

FakePlanner::~FakePlanner() { server_->Shutdown(); }

CallCounts FakePlanner::counts() const {
  absl::MutexLock lock(&mutex_);
  return counts_;
}

void FakePlanner::forget() {
  absl::MutexLock lock(&mutex_);
  stored_.clear();
}

void FakePlanner::set_store_nothing(bool value) {
  absl::MutexLock lock(&mutex_);
  store_nothing_ = value;
}

void FakePlanner::set_error(grpc::Status status) {
  absl::MutexLock lock(&mutex_);
  error_ = std::move(status);
}

void FakePlanner::set_put_error(grpc::Status status) {
  absl::MutexLock lock(&mutex_);
  put_error_ = std::move(status);
}

void FakePlanner::set_delay(absl::Duration delay) {
  absl::MutexLock lock(&mutex_);
  delay_ = delay;
}

void FakePlanner::set_grid(v1::CpsGrid grid, std::vector<int> chunk_sizes) {
  absl::MutexLock lock(&mutex_);
  grid_ = std::move(grid);
  chunk_sizes_ = std::move(chunk_sizes);
}

void FakePlanner::set_chunk_order(std::vector<int> order) {
  absl::MutexLock lock(&mutex_);
  chunk_order_ = std::move(order);
}

void FakePlanner::set_batch_indices(std::vector<uint32_t> indices) {
  absl::MutexLock lock(&mutex_);
  batch_indices_ = std::move(indices);
}

template <typename Request>
grpc::Status FakePlanner::Admit(const Request& request) {
  absl::MutexLock lock(&mutex_);
  if (request.scene_source_case() == Request::kSceneId) {
    ++counts_.by_id;
    if (!stored_.contains(request.scene_id())) {
      ++counts_.not_found;
      return grpc::Status(grpc::StatusCode::NOT_FOUND,
                          absl::StrCat("scene_id: no scene \"", request.scene_id(),
                                       "\" is stored on this server"));
    }
  } else if (request.scene_source_case() == Request::kScene) {
    ++counts_.inline_scene;
  }
  return error_;
}

grpc::Status FakePlanner::PlanPath(grpc::ServerContext* /*context*/,
                                   const v1::PlanPathRequest* request,
                                   v1::PlanPathResponse* response) {
  if (grpc::Status s = Admit(*request); !s.ok()) return s;
  absl::Duration delay;
  {
    absl::MutexLock lock(&mutex_);
    delay = delay_;
  }
  absl::SleepFor(delay);
  response->set_status(v1::PLAN_STATUS_FOUND);
  *response->mutable_path()->mutable_start() = request->start();
  *response->mutable_path()->mutable_goal() = request->goal();
  return grpc::Status::OK;
}

grpc::Status FakePlanner::ComputeCps(grpc::ServerContext* /*context*/,
                                     const v1::ComputeCpsRequest* request,
                                     v1::ComputeCpsResponse* response) {
  if (grpc::Status s = Admit(*request); !s.ok()) return s;
  absl::MutexLock lock(&mutex_);
  *response->mutable_cps() = grid_;
  return grpc::Status::OK;
}

grpc::Status FakePlanner::StreamCps(grpc::ServerContext* /*context*/,
                                    const v1::StreamCpsRequest* request,
                                    grpc::ServerWriter<v1::StreamCpsResponse>* writer) {
  if (grpc::Status s = Admit(*request); !s.ok()) return s;
  std::vector<v1::StreamCpsResponse> chunks;
  std::vector<int> order;
  {
    absl::MutexLock lock(&mutex_);
    const auto n = static_cast<uint32_t>(grid_.slices_size());
    int next = 0;
    for (const int size : chunk_sizes_) {
      v1::StreamCpsResponse chunk;
      chunk.set_theta_slices(n);
      chunk.set_first_slice(static_cast<uint32_t>(next));
      for (int i = 0; i < size && next < grid_.slices_size(); ++i) {
        *chunk.add_slices() = grid_.slices(next++);
      }
      chunk.set_slices_done(static_cast<uint32_t>(next));
      chunks.push_back(std::move(chunk));
    }
    if (!chunks.empty()) {
      v1::CpsGrid frame = grid_;
      frame.clear_slices();
      *chunks.back().mutable_frame() = std::move(frame);
    }
    order = chunk_order_;
  }
  if (order.empty()) {
    order.resize(chunks.size());
    std::iota(order.begin(), order.end(), 0);
  }
  for (const int i : order) writer->Write(chunks[static_cast<size_t>(i)]);
  return grpc::Status::OK;
}

grpc::Status FakePlanner::PutScene(grpc::ServerContext* /*context*/,
                                   const v1::PutSceneRequest* request,
                                   v1::PutSceneResponse* response) {
  absl::MutexLock lock(&mutex_);
  ++counts_.put_scene;
  if (!put_error_.ok()) return put_error_;
  // The same scene gets the same id, as on the real server.
  for (const auto& [id, scene] : stored_) {
    if (scene.SerializeAsString() == request->scene().SerializeAsString()) {
      response->set_scene_id(id);
      return grpc::Status::OK;
    }
  }
  const std::string id = absl::StrCat("id-", next_id_++);
  if (!store_nothing_) stored_[id] = request->scene();
  response->set_scene_id(id);
  return grpc::Status::OK;
}

grpc::Status FakePlanner::PlanBatch(grpc::ServerContext* /*context*/,
                                    const v1::PlanBatchRequest* request,
                                    grpc::ServerWriter<v1::PlanBatchResponse>* writer) {
  if (grpc::Status s = Admit(*request); !s.ok()) return s;
  std::vector<uint32_t> indices;
  {
    absl::MutexLock lock(&mutex_);
    indices = batch_indices_;
  }
  if (indices.empty()) {
    for (int i = 0; i < request->queries_size(); ++i) {
      indices.push_back(static_cast<uint32_t>(i));
    }
  }
  for (const uint32_t i : indices) {
    v1::PlanBatchResponse response;
    response.set_index(i);
    const v1::Query& query = request->queries(static_cast<int>(i));
    if (query.start().x() < 0) {  // The fake's idea of a bad query.
      response.mutable_error()->set_code(static_cast<int>(grpc::INVALID_ARGUMENT));
      response.mutable_error()->set_message(
          absl::StrCat("queries[", i, "].start: outside scene.workspace"));
    } else {
      response.set_status(v1::PLAN_STATUS_FOUND);
      *response.mutable_path()->mutable_start() = query.start();
      *response.mutable_path()->mutable_goal() = query.goal();
    }
    writer->Write(response);
  }
  return grpc::Status::OK;
}

}  // namespace parapath::testing_fake
