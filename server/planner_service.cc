#include "server/planner_service.h"

#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/planner.h"
#include "core/planner3.h"
#include "core/status_macros.h"
#include "proto/convert_map.h"
#include "spdlog/spdlog.h"

namespace parapath {
namespace {

using Clock = std::chrono::steady_clock;

// A RESOURCE_EXHAUSTED status with the server flag that sets the limit
// appended; other statuses unchanged.
absl::Status NameFlag(const absl::Status& s, absl::string_view flag) {
  if (s.code() != absl::StatusCode::kResourceExhausted) return s;
  return absl::ResourceExhaustedError(absl::StrCat(s.message(), " (", flag, ")"));
}

// Checks start and goal (named below `prefix`) against the cells of a scene
// imported from a map; OK for a scene without cells.
absl::Status CheckMapEndpoints(const StoredScene& stored, Point2 start, Point2 goal,
                               absl::string_view prefix) {
  if (!stored.grid.has_value()) return absl::OkStatus();
  RETURN_IF_ERROR(
      CheckEndpointCell(*stored.grid, stored.rule, start, absl::StrCat(prefix, "start")));
  return CheckEndpointCell(*stored.grid, stored.rule, goal, absl::StrCat(prefix, "goal"));
}

grpc::Status ToGrpc(const absl::Status& s) {
  if (s.ok()) return grpc::Status::OK;
  return grpc::Status(static_cast<grpc::StatusCode>(s.code()), std::string(s.message()));
}

// The call's deadline on the steady clock (max when it has none).
Clock::time_point SteadyDeadline(const grpc::CallbackServerContext* context) {
  const std::chrono::system_clock::time_point d = context->deadline();
  if (d == std::chrono::system_clock::time_point::max()) return Clock::time_point::max();
  const auto left = d - std::chrono::system_clock::now();
  if (left > std::chrono::hours(24 * 365)) return Clock::time_point::max();
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(left);
}

// The value of the call's `authorization` metadata, if any (the first, when
// a client sends several).
std::optional<std::string> AuthorizationOf(const grpc::CallbackServerContext* context) {
  const auto& metadata = context->client_metadata();
  if (auto it = metadata.find("authorization"); it != metadata.end()) {
    return std::string(it->second.data(), it->second.size());
  }
  return std::nullopt;
}

std::string RequestIdOf(const grpc::CallbackServerContext* context) {
  static std::atomic<uint64_t> next{1};
  const auto& metadata = context->client_metadata();
  if (auto it = metadata.find("x-request-id"); it != metadata.end()) {
    return std::string(it->second.data(), std::min<size_t>(it->second.size(), 128));
  }
  return absl::StrCat("srv-", next.fetch_add(1, std::memory_order_relaxed));
}

// What every call has: its record, its stop token, and the time it started.
class CallBase {
 public:
  CallBase(PlannerService* service, grpc::CallbackServerContext* context,
           const char* method)
      : service_(service),
        deadline_(SteadyDeadline(context)),
        start_(Clock::now()),
        // Copied only when checked: most servers ask for no token.
        authorization_(service->authenticates() ? AuthorizationOf(context)
                                                : std::nullopt) {
    record_.method = method;
    record_.request_id = RequestIdOf(context);
  }

  [[nodiscard]] StopToken stop() const { return StopToken(deadline_, &cancelled_); }
  // Authenticates the call, then counts it against max_concurrent_calls: OK,
  // or why it is refused. A call refused for its token takes no place.
  [[nodiscard]] absl::Status Admit() {
    RETURN_IF_ERROR(
        service_->Authenticate(authorization_.has_value() ? &*authorization_ : nullptr));
    absl::Status s = service_->Admit(&cancelled_);
    admitted_ = s.ok();
    return s;
  }
  void Cancel() { cancelled_.store(true, std::memory_order_relaxed); }
  [[nodiscard]] bool cancelled() const {
    return cancelled_.load(std::memory_order_relaxed);
  }
  PlannerService::CallRecord& record() { return record_; }

 protected:
  // Just before Finish: logs and records the call, and frees its place under
  // max_concurrent_calls.
  void Account(const absl::Status& status) {
    const double seconds = std::chrono::duration<double>(Clock::now() - start_).count();
    service_->Record(record_, status, seconds, admitted_);
  }

  // From OnDone, once gRPC has sent the status: only then may a drain that
  // waits for unfinished calls stop gRPC without cancelling this one.
  void Leave() {
    if (admitted_) service_->Leave(&cancelled_);
  }

  // The status the call ends with: `status`, except that a call stopped at
  // the end of a drain's grace (PlannerService::AbortAdmitted) ends
  // UNAVAILABLE, which clients retry, instead of CANCELLED.
  [[nodiscard]] absl::Status Outcome(const absl::Status& status) const {
    if (status.code() == absl::StatusCode::kCancelled && service_->aborting()) {
      return absl::UnavailableError(
          "the server is shutting down and its shutdown grace ended before this call "
          "did; retry on another replica");
    }
    return status;
  }

  PlannerService* const service_;

 private:
  const Clock::time_point deadline_;
  const Clock::time_point start_;
  const std::optional<std::string> authorization_;
  mutable std::atomic<bool> cancelled_{false};
  bool admitted_ = false;
  PlannerService::CallRecord record_;
};

// A unary call: admission, then `work` on the call pool, then Finish.
class UnaryCall final : public grpc::ServerUnaryReactor, public CallBase {
 public:
  using CallBase::CallBase;

  void Run(std::function<absl::Status(UnaryCall*)> work) {
    if (absl::Status s = Admit(); !s.ok()) {
      Complete(s);
      return;
    }
    service_->call_pool()->Schedule([this, work = std::move(work)] {
      absl::Status s = stop().Check();  // The deadline may pass in the queue.
      if (s.ok()) s = work(this);
      Complete(s);
    });
  }

  void OnCancel() override { Cancel(); }
  void OnDone() override {
    Leave();
    delete this;
  }

 private:
  void Complete(const absl::Status& s) {
    const absl::Status outcome = Outcome(s);
    Account(outcome);
    Finish(ToGrpc(outcome));
  }
};

// A server-streaming call. Messages are queued by producers on any thread and
// written one at a time; Finish comes after the last write.
template <typename Message>
class StreamCall : public grpc::ServerWriteReactor<Message>, public CallBase {
 public:
  using CallBase::CallBase;

  void OnCancel() override {
    Cancel();
    std::lock_guard<std::mutex> lock(mu_);
    space_.notify_all();
  }
  void OnDone() override {
    Leave();
    delete this;
  }

  void OnWriteDone(bool ok) override {
    std::unique_lock<std::mutex> lock(mu_);
    writing_ = false;
    if (!ok) Cancel();  // The client is gone: stop producing.
    space_.notify_all();
    Pump(&lock);
  }

 protected:
  // Queues `m`; blocks while more than kMaxQueued messages wait, unless the
  // call is cancelled. Returns false when cancelled.
  bool Push(Message m, bool block) {
    std::unique_lock<std::mutex> lock(mu_);
    if (block) {
      space_.wait(lock, [&] { return queue_.size() < kMaxQueued || cancelled(); });
    }
    if (cancelled()) return false;
    queue_.push_back(std::move(m));
    Pump(&lock);
    return true;
  }

  // The producer is done: finish once every queued message is written (or at
  // once, dropping them, on an error).
  void Close(const absl::Status& status) {
    std::unique_lock<std::mutex> lock(mu_);
    closed_ = true;
    status_ = status;
    if (!status.ok()) queue_.clear();
    Pump(&lock);
  }

 private:
  static constexpr size_t kMaxQueued = 16;

  // Starts the next write, or Finish when closed and drained. Calls into gRPC
  // outside the lock.
  void Pump(std::unique_lock<std::mutex>* lock) {
    if (writing_ || finished_) return;
    if (!queue_.empty()) {
      writing_ = true;
      current_ = std::move(queue_.front());
      queue_.pop_front();
      space_.notify_all();
      lock->unlock();
      this->StartWrite(&current_);
      return;
    }
    if (!closed_) return;
    finished_ = true;
    const absl::Status status = this->Outcome(status_);
    lock->unlock();
    Account(status);
    this->Finish(ToGrpc(status));
  }

  std::mutex mu_;
  std::condition_variable space_;
  std::deque<Message> queue_;  // GUARDED_BY(mu_)
  Message current_;            // GUARDED_BY(mu_): the message being written.
  bool writing_ = false;       // GUARDED_BY(mu_)
  bool closed_ = false;        // GUARDED_BY(mu_)
  bool finished_ = false;      // GUARDED_BY(mu_)
  absl::Status status_;        // GUARDED_BY(mu_)
};

// StreamCps: slices are streamed in order as the mapper finishes them.
class CpsStreamCall final : public StreamCall<v1::StreamCpsResponse> {
 public:
  CpsStreamCall(PlannerService* service, grpc::CallbackServerContext* context,
                const v1::StreamCpsRequest* request)
      : StreamCall(service, context, "StreamCps"), request_(request) {}

  void Start() {
    if (absl::Status s = Admit(); !s.ok()) {
      Close(s);
      return;
    }
    service_->call_pool()->Schedule([this] { Close(Produce()); });
  }

 private:
  absl::Status Produce() {
    RETURN_IF_ERROR(stop().Check());
    ASSIGN_OR_RETURN(PlanQuery q, service_->ResolveQuery(*request_, &record()));
    const uint32_t n = q.options.plan.theta_slices;
    done_.assign(n, false);
    absl::StatusOr<Cps> cps =
        MapQuery(*q.scene, q.start, q.goal, q.options.plan, service_->mapper_pool(),
                 stop(), [this, n](const CpsSlice* slices, size_t begin, size_t end) {
                   OnSlices(slices, begin, end, n);
                 });
    if (!cps.ok()) return cps.status();
    // The last chunk: the rest of the CpsGrid, no slices.
    v1::StreamCpsResponse last;
    last.set_theta_slices(n);
    last.set_first_slice(n);
    last.set_slices_done(n);
    *last.mutable_frame() = FrameToProto(*cps);
    if (q.options.cps_raster_rho_cells > 0) {
      const v1::CpsGrid with_raster = ToProto(*cps, q.options.cps_raster_rho_cells);
      last.mutable_frame()->set_rho_cells(with_raster.rho_cells());
      last.mutable_frame()->set_raster(with_raster.raster());
    }
    if (!Push(std::move(last), /*block=*/false)) return stop().Check();
    return absl::OkStatus();
  }

  // From mapping threads: marks [begin, end) done and queues every slice that
  // is now done and follows the ones already queued.
  void OnSlices(const CpsSlice* slices, size_t begin, size_t end, uint32_t n) {
    v1::StreamCpsResponse chunk;
    {
      std::lock_guard<std::mutex> lock(order_mu_);
      for (size_t i = begin; i < end; ++i) done_[i] = true;
      if (next_ >= n || !done_[next_]) return;
      chunk.set_theta_slices(n);
      chunk.set_first_slice(static_cast<uint32_t>(next_));
      while (next_ < n && done_[next_]) *chunk.add_slices() = ToProto(slices[next_++]);
      chunk.set_slices_done(static_cast<uint32_t>(next_));
      // Queue under order_mu_ so that chunks are queued in slice order.
      Push(std::move(chunk), /*block=*/false);
    }
  }

  const v1::StreamCpsRequest* const request_;
  std::mutex order_mu_;
  std::vector<bool> done_;  // GUARDED_BY(order_mu_)
  size_t next_ = 0;         // GUARDED_BY(order_mu_): first slice not yet queued.
};

// What PlanBatch and PlanBatch3 differ in: the message and core types, how a
// query is converted and planned, and what the call record counts.
struct Batch2D {
  using Request = v1::PlanBatchRequest;
  using Response = v1::PlanBatchResponse;
  using Scene = StoredScene;
  static constexpr const char* kRpc = "PlanBatch";

  static absl::StatusOr<RequestOptions> Options(const Request& request) {
    return OptionsFromProto(request.options());
  }
  static Response Refused(uint32_t index, const absl::Status& error) {
    return BatchErrorResponse(index, error);
  }
  static void Count(const Scene& stored, const RequestOptions& options,
                    PlannerService::CallRecord* record) {
    record->edges = stored.scene.num_edges();
    record->slices = options.plan.theta_slices;
  }
  static absl::Status PlanOne(const Request& request, const Scene& stored,
                              const RequestOptions& options, int i, ThreadPool* pool,
                              const StopToken& stop, Response* response) {
    const std::string field = absl::StrCat("queries[", i, "]");
    const v1::Query& query = request.queries(i);
    if (stored.grid.has_value() && query.has_start() && query.has_goal()) {
      // The cell's reason first: it says more than "inside scene.obstacles[k]".
      ASSIGN_OR_RETURN(Point2 start,
                       PointFromProto(query.start(), absl::StrCat(field, ".start")));
      ASSIGN_OR_RETURN(Point2 goal,
                       PointFromProto(query.goal(), absl::StrCat(field, ".goal")));
      RETURN_IF_ERROR(CheckMapEndpoints(stored, start, goal, absl::StrCat(field, ".")));
    }
    ASSIGN_OR_RETURN(Endpoints q, QueryFromProto(request.queries(i), stored.scene,
                                                 options.plan, field));
    ASSIGN_OR_RETURN(PlanResult r,
                     Plan(stored.scene, q.start, q.goal, options.plan, pool, stop));
    *response = ToBatchResponse(ToProto(r, options), static_cast<uint32_t>(i));
    return absl::OkStatus();
  }
};

struct Batch3D {
  using Request = v1::PlanBatch3Request;
  using Response = v1::PlanBatch3Response;
  using Scene = Scene3;
  static constexpr const char* kRpc = "PlanBatch3";

  static absl::StatusOr<RequestOptions3> Options(const Request& request) {
    return OptionsFromProto(request.options());
  }
  static Response Refused(uint32_t index, const absl::Status& error) {
    return Batch3ErrorResponse(index, error);
  }
  static void Count(const Scene& scene, const RequestOptions3& options,
                    PlannerService::CallRecord* record) {
    record->edges = scene.num_triangles();
    record->slices = options.plan.theta_slices * options.plan.phi_slices;
  }
  static absl::Status PlanOne(const Request& request, const Scene& scene,
                              const RequestOptions3& options, int i, ThreadPool* pool,
                              const StopToken& stop, Response* response) {
    ASSIGN_OR_RETURN(Endpoints3 q,
                     Query3FromProto(request.queries(i), scene, options.plan,
                                     absl::StrCat("queries[", i, "]")));
    ASSIGN_OR_RETURN(Plan3Result r,
                     Plan3(scene, q.start, q.goal, options.plan, pool, stop));
    *response = ToBatchResponse(ToProto(r, options), static_cast<uint32_t>(i));
    return absl::OkStatus();
  }
};

// PlanBatch and PlanBatch3: one response per query, in input order. A query
// that fails answers with its error in the stream; a stop ends the call.
template <typename Kind>
class BatchCall final : public StreamCall<typename Kind::Response> {
 public:
  using Request = typename Kind::Request;
  using Response = typename Kind::Response;

  BatchCall(PlannerService* service, grpc::CallbackServerContext* context,
            const Request* request)
      : StreamCall<Response>(service, context, Kind::kRpc), request_(request) {}

  void Start() {
    if (absl::Status s = this->Admit(); !s.ok()) {
      this->Close(s);
      return;
    }
    this->service_->call_pool()->Schedule([this] { this->Close(Produce()); });
  }

 private:
  absl::Status Produce() {
    PlannerService* const service = this->service_;
    RETURN_IF_ERROR(this->stop().Check());
    const int count = request_->queries_size();
    this->record().queries = static_cast<size_t>(count);
    if (static_cast<size_t>(count) > service->config().max_batch_queries) {
      return absl::ResourceExhaustedError(
          absl::StrCat("queries: ", count, " queries, over this server's limit of ",
                       service->config().max_batch_queries, " (--max-batch-queries)"));
    }
    ASSIGN_OR_RETURN(auto options, Kind::Options(*request_));
    RETURN_IF_ERROR(service->CheckSliceLimit(options.plan.theta_slices));
    ASSIGN_OR_RETURN(std::shared_ptr<const typename Kind::Scene> scene,
                     service->ResolveScene(*request_, options.plan.robot_radius));
    Kind::Count(*scene, options, &this->record());
    for (int i = 0; i < count; ++i) {
      RETURN_IF_ERROR(this->stop().Check());
      Response response;
      absl::Status query_status = Kind::PlanOne(
          *request_, *scene, options, i, service->mapper_pool(), this->stop(), &response);
      if (query_status.code() == absl::StatusCode::kCancelled ||
          query_status.code() == absl::StatusCode::kDeadlineExceeded) {
        return query_status;
      }
      if (!query_status.ok()) {
        response = Kind::Refused(static_cast<uint32_t>(i), query_status);
      }
      if (!this->Push(std::move(response), /*block=*/true)) return this->stop().Check();
    }
    return absl::OkStatus();
  }

  const Request* const request_;
};

}  // namespace

PlannerService::PlannerService(const ServerConfig& config, ThreadPool* mapper_pool,
                               ThreadPool* call_pool, SceneStore* store, Metrics* metrics,
                               const BearerTokens* tokens)
    : config_(config),
      mapper_pool_(mapper_pool),
      call_pool_(call_pool),
      store_(store),
      metrics_(metrics),
      tokens_(tokens) {}

absl::Status PlannerService::Authenticate(const std::string* authorization) const {
  if (tokens_ == nullptr) return absl::OkStatus();
  return tokens_->Check(authorization);
}

absl::Status PlannerService::Admit(std::atomic<bool>* cancel) {
  if (draining_.load(std::memory_order_acquire)) {
    return absl::UnavailableError(
        "the server is shutting down; retry on another replica");
  }
  if (inflight_.fetch_add(1, std::memory_order_acq_rel) >= config_.max_concurrent_calls) {
    inflight_.fetch_sub(1, std::memory_order_relaxed);
    return absl::ResourceExhaustedError(
        absl::StrCat("server busy: ", config_.max_concurrent_calls,
                     " calls in flight, the limit (--max-concurrent-calls)"));
  }
  unfinished_.fetch_add(1, std::memory_order_acq_rel);
  std::lock_guard<std::mutex> lock(admitted_mu_);
  admitted_.insert(cancel);
  if (aborting_.load(std::memory_order_relaxed)) cancel->store(true);
  return absl::OkStatus();
}

void PlannerService::BeginDrain() { draining_.store(true, std::memory_order_release); }

void PlannerService::AbortAdmitted() {
  std::lock_guard<std::mutex> lock(admitted_mu_);
  aborting_.store(true, std::memory_order_release);
  for (std::atomic<bool>* cancel : admitted_) cancel->store(true);
}

void PlannerService::Leave(std::atomic<bool>* cancel) {
  {
    std::lock_guard<std::mutex> lock(admitted_mu_);
    admitted_.erase(cancel);
  }
  unfinished_.fetch_sub(1, std::memory_order_acq_rel);
}

void PlannerService::Record(const CallRecord& record, const absl::Status& status,
                            double seconds, bool admitted) {
  if (admitted) inflight_.fetch_sub(1, std::memory_order_acq_rel);
  const std::string code = absl::StatusCodeToString(status.code());
  metrics_->RecordCall(record.method, code, seconds);
  spdlog::info("{} id={} edges={} slices={} queries={} status={} ms={:.3f}{}{}",
               record.method, record.request_id, record.edges, record.slices,
               record.queries, code, seconds * 1e3,
               status.ok() ? "" : " error=", std::string(status.message()));
}

absl::Status PlannerService::CheckSliceLimit(uint32_t theta_slices) const {
  if (theta_slices <= config_.max_slices) return absl::OkStatus();
  return absl::ResourceExhaustedError(absl::StrCat(
      "options.theta_slices: ", theta_slices, " is over this server's limit of ",
      config_.max_slices, " (--max-slices)"));
}

template <typename Request>
absl::StatusOr<PlanQuery> PlannerService::ResolveQuery(const Request& request,
                                                       CallRecord* record) {
  SceneLimits limits;
  limits.max_edges = config_.max_edges;
  absl::StatusOr<PlanQuery> q = PlanQueryFromProto(request, limits);
  if (!q.ok()) return q.status();
  record->slices = q->options.plan.theta_slices;
  RETURN_IF_ERROR(CheckSliceLimit(q->options.plan.theta_slices));
  if (q->scene == nullptr) {
    std::shared_ptr<const StoredScene> stored = store_->Get<StoredScene>(q->scene_id);
    if (stored == nullptr) {
      return absl::NotFoundError(absl::StrCat(
          "scene_id: no scene \"", q->scene_id,
          "\" is stored on this server (never stored here, or evicted); store it "
          "with PutScene or send it inline"));
    }
    RETURN_IF_ERROR(CheckMapEndpoints(*stored, q->start, q->goal, ""));
    GrowStored(q->scene_id, *stored, q->options.plan.robot_radius);
    // The scene inside the stored value, sharing its ownership.
    std::shared_ptr<const Scene> scene(stored, &stored->scene);
    RETURN_IF_ERROR(AttachScene(std::move(scene), &*q));
  }
  record->edges = q->scene->num_edges();
  return q;
}

void PlannerService::GrowStored(const std::string& id, const StoredScene& stored,
                                double robot_radius) {
  if (!(robot_radius > 0.0)) return;
  const size_t before = stored.ByteSize();
  static_cast<void>(stored.scene.GrownEdges(robot_radius));
  if (stored.ByteSize() != before) store_->Recount(id);
}

absl::StatusOr<std::shared_ptr<const StoredScene>> PlannerService::ResolveScene(
    const v1::PlanBatchRequest& request, double robot_radius) {
  switch (request.scene_source_case()) {
    case v1::PlanBatchRequest::kScene: {
      SceneLimits limits;
      limits.max_edges = config_.max_edges;
      ASSIGN_OR_RETURN(Scene scene, SceneFromProto(request.scene(), limits));
      return std::make_shared<const StoredScene>(StoredScene{std::move(scene), {}, {}});
    }
    case v1::PlanBatchRequest::kSceneId: {
      RETURN_IF_ERROR(ValidateSceneId(request.scene_id()));
      std::shared_ptr<const StoredScene> scene =
          store_->Get<StoredScene>(request.scene_id());
      if (scene == nullptr) {
        return absl::NotFoundError(absl::StrCat(
            "scene_id: no scene \"", request.scene_id(),
            "\" is stored on this server (never stored here, or evicted); store it "
            "with PutScene or send it inline"));
      }
      GrowStored(request.scene_id(), *scene, robot_radius);
      return scene;
    }
    case v1::PlanBatchRequest::SCENE_SOURCE_NOT_SET:
      break;
  }
  return absl::InvalidArgumentError("scene: a batch needs a scene or a scene_id");
}

grpc::ServerUnaryReactor* PlannerService::PlanPath(grpc::CallbackServerContext* context,
                                                   const v1::PlanPathRequest* request,
                                                   v1::PlanPathResponse* response) {
  auto* call = new UnaryCall(this, context, "PlanPath");
  call->Run([this, request, response](UnaryCall* c) -> absl::Status {
    ASSIGN_OR_RETURN(PlanQuery q, ResolveQuery(*request, &c->record()));
    ASSIGN_OR_RETURN(PlanResult r, Plan(*q.scene, q.start, q.goal, q.options.plan,
                                        mapper_pool_, c->stop()));
    *response = ToProto(r, q.options);
    return absl::OkStatus();
  });
  return call;
}

grpc::ServerUnaryReactor* PlannerService::ComputeCps(grpc::CallbackServerContext* context,
                                                     const v1::ComputeCpsRequest* request,
                                                     v1::ComputeCpsResponse* response) {
  auto* call = new UnaryCall(this, context, "ComputeCps");
  call->Run([this, request, response](UnaryCall* c) -> absl::Status {
    ASSIGN_OR_RETURN(PlanQuery q, ResolveQuery(*request, &c->record()));
    ASSIGN_OR_RETURN(Cps cps, MapQuery(*q.scene, q.start, q.goal, q.options.plan,
                                       mapper_pool_, c->stop()));
    *response->mutable_cps() = ToProto(cps, q.options.cps_raster_rho_cells);
    return absl::OkStatus();
  });
  return call;
}

grpc::ServerWriteReactor<v1::StreamCpsResponse>* PlannerService::StreamCps(
    grpc::CallbackServerContext* context, const v1::StreamCpsRequest* request) {
  auto* call = new CpsStreamCall(this, context, request);
  call->Start();
  return call;
}

grpc::ServerUnaryReactor* PlannerService::PutScene(grpc::CallbackServerContext* context,
                                                   const v1::PutSceneRequest* request,
                                                   v1::PutSceneResponse* response) {
  auto* call = new UnaryCall(this, context, "PutScene");
  call->Run([this, request, response](UnaryCall* c) -> absl::Status {
    SceneLimits limits;
    limits.max_edges = config_.max_edges;
    ASSIGN_OR_RETURN(Scene scene, SceneFromProto(request->scene(), limits));
    c->record().edges = scene.num_edges();
    auto stored =
        std::make_shared<const StoredScene>(StoredScene{std::move(scene), {}, {}});
    // A stored scene keeps the navigation mesh its chains route on; build it
    // now, so that the store's byte budget counts it.
    static_cast<void>(stored->scene.nav_mesh());
    std::string id = SceneId(request->scene());
    const size_t bytes = stored->ByteSize() + id.size();
    const size_t edges = stored->scene.num_edges();
    RETURN_IF_ERROR(store_->Put(id, std::move(stored)));
    response->set_scene_id(std::move(id));
    response->set_edges(static_cast<uint32_t>(edges));
    response->set_stored_bytes(bytes);
    return absl::OkStatus();
  });
  return call;
}

grpc::ServerWriteReactor<v1::PlanBatchResponse>* PlannerService::PlanBatch(
    grpc::CallbackServerContext* context, const v1::PlanBatchRequest* request) {
  auto* call = new BatchCall<Batch2D>(this, context, request);
  call->Start();
  return call;
}

grpc::ServerUnaryReactor* PlannerService::ImportMap(grpc::CallbackServerContext* context,
                                                    const v1::ImportMapRequest* request,
                                                    v1::ImportMapResponse* response) {
  auto* call = new UnaryCall(this, context, "ImportMap");
  call->Run([this, request, response](UnaryCall* c) -> absl::Status {
    const Clock::time_point start = Clock::now();
    GridLimits grid_limits;
    grid_limits.max_cells = config_.max_map_cells;
    absl::StatusOr<MapGrid> grid = MapGridFromProto(*request, grid_limits);
    if (!grid.ok()) return NameFlag(grid.status(), "--max-map-cells");
    SceneLimits limits;
    limits.max_edges = config_.max_edges;
    absl::StatusOr<ImportedMap> map = ImportMapScene(*std::move(grid), limits);
    if (!map.ok()) return NameFlag(map.status(), "--max-edges");
    map->seconds = std::chrono::duration<double>(Clock::now() - start).count();
    c->record().edges = map->scene.num_edges();
    RETURN_IF_ERROR(c->stop().Check());
    v1::Scene scene = ToProto(map->scene);
    std::string id = MapSceneId(scene, ToProto(map->grid), map->rule);
    *response->mutable_stats() = ToProto(*map);
    if (request->include_scene()) *response->mutable_scene() = std::move(scene);
    auto stored = std::make_shared<const StoredScene>(
        StoredScene{std::move(map->scene), std::move(map->grid), map->rule});
    static_cast<void>(stored->scene.nav_mesh());  // Counted by the budget, as PutScene's.
    const size_t bytes = stored->ByteSize() + id.size();
    RETURN_IF_ERROR(store_->Put(id, std::move(stored)));
    response->set_scene_id(std::move(id));
    response->set_stored_bytes(bytes);
    return absl::OkStatus();
  });
  return call;
}

// ---- 3D ----

template <typename Request>
absl::StatusOr<PlanQuery3> PlannerService::ResolveQuery3(const Request& request,
                                                         CallRecord* record) {
  Scene3Limits limits;
  limits.max_triangles = config_.max_edges;
  absl::StatusOr<PlanQuery3> q = PlanQuery3FromProto(request, limits);
  if (!q.ok()) return q.status();
  record->slices = q->options.plan.theta_slices * q->options.plan.phi_slices;
  RETURN_IF_ERROR(CheckSliceLimit(q->options.plan.theta_slices));
  if (q->scene == nullptr) {
    std::shared_ptr<const Scene3> scene = store_->Get<Scene3>(q->scene_id);
    if (scene == nullptr) {
      return absl::NotFoundError(absl::StrCat(
          "scene_id: no 3D scene \"", q->scene_id,
          "\" is stored on this server (never stored here, or evicted); store it "
          "with PutScene3 or send it inline"));
    }
    RETURN_IF_ERROR(AttachScene3(std::move(scene), &*q));
  }
  record->edges = q->scene->num_triangles();
  return q;
}

absl::StatusOr<std::shared_ptr<const Scene3>> PlannerService::ResolveScene(
    const v1::PlanBatch3Request& request, double /*robot_radius: 3D cuts per plane*/) {
  switch (request.scene_source_case()) {
    case v1::PlanBatch3Request::kScene: {
      Scene3Limits limits;
      limits.max_triangles = config_.max_edges;
      ASSIGN_OR_RETURN(Scene3 scene, Scene3FromProto(request.scene(), limits));
      return std::make_shared<const Scene3>(std::move(scene));
    }
    case v1::PlanBatch3Request::kSceneId: {
      RETURN_IF_ERROR(ValidateSceneId(request.scene_id()));
      std::shared_ptr<const Scene3> scene = store_->Get<Scene3>(request.scene_id());
      if (scene == nullptr) {
        return absl::NotFoundError(absl::StrCat(
            "scene_id: no 3D scene \"", request.scene_id(),
            "\" is stored on this server (never stored here, or evicted); store it "
            "with PutScene3 or send it inline"));
      }
      return scene;
    }
    case v1::PlanBatch3Request::SCENE_SOURCE_NOT_SET:
      break;
  }
  return absl::InvalidArgumentError("scene: a batch needs a scene or a scene_id");
}

grpc::ServerUnaryReactor* PlannerService::PlanPath3(grpc::CallbackServerContext* context,
                                                    const v1::PlanPath3Request* request,
                                                    v1::PlanPath3Response* response) {
  auto* call = new UnaryCall(this, context, "PlanPath3");
  call->Run([this, request, response](UnaryCall* c) -> absl::Status {
    ASSIGN_OR_RETURN(PlanQuery3 q, ResolveQuery3(*request, &c->record()));
    ASSIGN_OR_RETURN(Plan3Result r, Plan3(*q.scene, q.start, q.goal, q.options.plan,
                                          mapper_pool_, c->stop()));
    *response = ToProto(r, q.options);
    return absl::OkStatus();
  });
  return call;
}

grpc::ServerUnaryReactor* PlannerService::ComputeCps3(
    grpc::CallbackServerContext* context, const v1::ComputeCps3Request* request,
    v1::ComputeCps3Response* response) {
  auto* call = new UnaryCall(this, context, "ComputeCps3");
  call->Run([this, request, response](UnaryCall* c) -> absl::Status {
    ASSIGN_OR_RETURN(PlanQuery3 q, ResolveQuery3(*request, &c->record()));
    ASSIGN_OR_RETURN(Cps3 cps, MapQuery3(*q.scene, q.start, q.goal, q.options.plan,
                                         mapper_pool_, c->stop()));
    *response->mutable_cps() = ToProto(cps);
    return absl::OkStatus();
  });
  return call;
}

grpc::ServerUnaryReactor* PlannerService::PutScene3(grpc::CallbackServerContext* context,
                                                    const v1::PutScene3Request* request,
                                                    v1::PutScene3Response* response) {
  auto* call = new UnaryCall(this, context, "PutScene3");
  call->Run([this, request, response](UnaryCall* c) -> absl::Status {
    Scene3Limits limits;
    limits.max_triangles = config_.max_edges;
    ASSIGN_OR_RETURN(Scene3 scene, Scene3FromProto(request->scene(), limits));
    c->record().edges = scene.num_triangles();
    auto stored = std::make_shared<const Scene3>(std::move(scene));
    std::string id = Scene3Id(request->scene());
    const size_t bytes = stored->ByteSize() + id.size();
    const size_t triangles = stored->num_triangles();
    RETURN_IF_ERROR(store_->Put(id, std::move(stored)));
    response->set_scene_id(std::move(id));
    response->set_triangles(static_cast<uint32_t>(triangles));
    response->set_stored_bytes(bytes);
    return absl::OkStatus();
  });
  return call;
}

grpc::ServerWriteReactor<v1::PlanBatch3Response>* PlannerService::PlanBatch3(
    grpc::CallbackServerContext* context, const v1::PlanBatch3Request* request) {
  auto* call = new BatchCall<Batch3D>(this, context, request);
  call->Start();
  return call;
}

}  // namespace parapath
