// Transport security and authentication of a real PlannerServer in-process on
// 127.0.0.1:0 (docs/security.md): TLS (--tls-cert, --tls-key), mutual TLS
// (--tls-client-ca) and bearer tokens (--auth-token-file), called through the
// generated stub and through PlannerClient (client/credentials.h).
//
// The certificates are made with the openssl program when the suite starts,
// in a temporary folder that is removed at the end
// (tests/integration/test_certificates.h); nothing secret is committed.
//
// Every refusal is checked from the client's side: a client that does not
// trust the server's CA, a client without a certificate (or with one from
// another CA) under mutual TLS, and a call without the right token all fail,
// while the right client, on the same server, is served.

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "client/credentials.h"
#include "client/planner_client.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "parapath/v1/planner.grpc.pb.h"
#include "proto/convert.h"
#include "proto/convert3.h"
#include "server/server.h"
#include "tests/integration/server_test_util.h"
#include "tests/integration/test_certificates.h"

namespace parapath {
namespace {

using integration::HealthCheck;
using integration::HttpGet;
using integration::MetricValue;
using integration::StatusText;
using integration::TestCertificates;
using integration::WaitFor;
using HealthResponse = grpc::health::v1::HealthCheckResponse;

constexpr char kToken[] = "3f9c1e0b7a5d4c2e8f6a1b3c5d7e9f0a";
constexpr char kRotatedToken[] = "new-token-0123456789abcdef";

v1::Point2 MakePoint(double x, double y) {
  v1::Point2 p;
  p.set_x(x);
  p.set_y(y);
  return p;
}

// An empty 10 x 10 room, from (1, 1) to (9, 9): FOUND.
v1::PlanPathRequest EmptyRoomRequest() {
  v1::PlanPathRequest request;
  v1::Polygon2* workspace = request.mutable_scene()->mutable_workspace();
  for (const auto& [x, y] : {std::pair{0, 0}, {10, 0}, {10, 10}, {0, 10}}) {
    *workspace->add_points() = MakePoint(x, y);
  }
  *request.mutable_start() = MakePoint(1, 1);
  *request.mutable_goal() = MakePoint(9, 9);
  request.mutable_options()->set_theta_slices(64);
  return request;
}

// A channel to the server on 127.0.0.1:port with `credentials`; the
// certificate's name is checked against `server_name` when given.
std::shared_ptr<grpc::Channel> Channel(
    int port, const std::shared_ptr<grpc::ChannelCredentials>& credentials,
    const std::string& server_name = "") {
  grpc::ChannelArguments args;
  if (!server_name.empty()) args.SetSslTargetNameOverride(server_name);
  return grpc::CreateCustomChannel(absl::StrCat("127.0.0.1:", port), credentials, args);
}

// One PlanPath on `channel` with an optional authorization header; a 5 s
// deadline so that a refused handshake ends the call.
grpc::Status PlanOn(const std::shared_ptr<grpc::Channel>& channel,
                    const std::optional<std::string>& authorization = std::nullopt) {
  auto stub = v1::PlannerService::NewStub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
  if (authorization.has_value()) context.AddMetadata("authorization", *authorization);
  v1::PlanPathResponse response;
  grpc::Status s = stub->PlanPath(&context, EmptyRoomRequest(), &response);
  if (s.ok() && response.status() != v1::PLAN_STATUS_FOUND) {
    return grpc::Status(grpc::StatusCode::INTERNAL, "not FOUND");
  }
  return s;
}

// Each of the five Planner rpcs once on `stub`, with `authorization` (when
// set); returns the statuses in the order PlanPath, ComputeCps, StreamCps,
// PutScene, PlanBatch.
std::vector<std::pair<const char*, grpc::Status>> EveryRpc(
    v1::PlannerService::Stub* stub, const std::optional<std::string>& authorization) {
  auto prepare = [&](grpc::ClientContext* context) {
    context->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    if (authorization.has_value()) context->AddMetadata("authorization", *authorization);
  };
  const v1::PlanPathRequest request = EmptyRoomRequest();
  std::vector<std::pair<const char*, grpc::Status>> out;
  {
    grpc::ClientContext context;
    prepare(&context);
    v1::PlanPathResponse response;
    out.emplace_back("PlanPath", stub->PlanPath(&context, request, &response));
  }
  {
    grpc::ClientContext context;
    prepare(&context);
    v1::ComputeCpsResponse grid;
    out.emplace_back("ComputeCps",
                     stub->ComputeCps(&context, ToComputeCpsRequest(request), &grid));
  }
  {
    grpc::ClientContext context;
    prepare(&context);
    auto reader = stub->StreamCps(&context, ToStreamCpsRequest(request));
    v1::StreamCpsResponse chunk;
    while (reader->Read(&chunk)) {
    }
    out.emplace_back("StreamCps", reader->Finish());
  }
  {
    grpc::ClientContext context;
    prepare(&context);
    v1::PutSceneRequest put;
    *put.mutable_scene() = request.scene();
    v1::PutSceneResponse response;
    out.emplace_back("PutScene", stub->PutScene(&context, put, &response));
  }
  {
    grpc::ClientContext context;
    prepare(&context);
    v1::PlanBatchRequest batch;
    *batch.mutable_scene() = request.scene();
    *batch.mutable_options() = request.options();
    v1::Query* q = batch.add_queries();
    *q->mutable_start() = request.start();
    *q->mutable_goal() = request.goal();
    auto reader = stub->PlanBatch(&context, batch);
    v1::PlanBatchResponse response;
    while (reader->Read(&response)) {
    }
    out.emplace_back("PlanBatch", reader->Finish());
  }
  // The 3D calls: a 10^3 room with a cube in the middle.
  v1::PlanPath3Request request3;
  {
    auto point = [](double x, double y, double z) {
      v1::Point3 p;
      p.set_x(x);
      p.set_y(y);
      p.set_z(z);
      return p;
    };
    *request3.mutable_scene()->mutable_workspace()->mutable_min() = point(0, 0, 0);
    *request3.mutable_scene()->mutable_workspace()->mutable_max() = point(10, 10, 10);
    v1::Box3* box = request3.mutable_scene()->add_boxes();
    *box->mutable_min() = point(4, 4, 4);
    *box->mutable_max() = point(6, 6, 6);
    *request3.mutable_start() = point(1, 5, 5);
    *request3.mutable_goal() = point(9, 5, 5);
    request3.mutable_options()->set_phi_slices(4);
    request3.mutable_options()->mutable_plan()->set_theta_slices(90);
  }
  {
    grpc::ClientContext context;
    prepare(&context);
    v1::PlanPath3Response response;
    out.emplace_back("PlanPath3", stub->PlanPath3(&context, request3, &response));
  }
  {
    grpc::ClientContext context;
    prepare(&context);
    v1::ComputeCps3Response grid;
    out.emplace_back("ComputeCps3",
                     stub->ComputeCps3(&context, ToComputeCps3Request(request3), &grid));
  }
  {
    grpc::ClientContext context;
    prepare(&context);
    v1::PutScene3Request put;
    *put.mutable_scene() = request3.scene();
    v1::PutScene3Response response;
    out.emplace_back("PutScene3", stub->PutScene3(&context, put, &response));
  }
  {
    grpc::ClientContext context;
    prepare(&context);
    v1::PlanBatch3Request batch;
    *batch.mutable_scene() = request3.scene();
    *batch.mutable_options() = request3.options();
    v1::Query3* q = batch.add_queries();
    *q->mutable_start() = request3.start();
    *q->mutable_goal() = request3.goal();
    auto reader = stub->PlanBatch3(&context, batch);
    v1::PlanBatch3Response response;
    while (reader->Read(&response)) {
    }
    out.emplace_back("PlanBatch3", reader->Finish());
  }
  return out;
}

class SecurityTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    absl::StatusOr<TestCertificates> made = TestCertificates::Make();
    if (made.ok()) {
      certs_ = new TestCertificates(*std::move(made));
    } else {
      make_error_ = new std::string(made.status().ToString());
    }
  }
  static void TearDownTestSuite() {
    delete certs_;
    certs_ = nullptr;
    delete make_error_;
    make_error_ = nullptr;
  }

  void SetUp() override {
    ASSERT_NE(certs_, nullptr) << "making the test certificates failed: "
                               << (make_error_ != nullptr ? *make_error_ : "");
  }

  static ServerConfig Config() {
    ServerConfig config;
    config.listen = "127.0.0.1:0";
    config.threads = 2;
    config.call_threads = 2;
    config.metrics_listen = "127.0.0.1:0";
    config.shutdown_grace = std::chrono::milliseconds(2000);
    return config;
  }
  static ServerConfig TlsConfig() {
    ServerConfig config = Config();
    config.tls_cert_file = certs_->Path("server.pem");
    config.tls_key_file = certs_->Path("server.key");
    return config;
  }
  static ServerConfig MutualTlsConfig() {
    ServerConfig config = TlsConfig();
    config.tls_client_ca_file = certs_->Path("ca.pem");
    return config;
  }
  static ServerConfig TokenConfig(ServerConfig config = Config()) {
    config.auth_token_file = certs_->Write(
        "tokens",
        absl::StrCat("# accepted tokens\n", kToken, "\n\n  ", kRotatedToken, "  \n"));
    return config;
  }

  void Start(const ServerConfig& config) {
    absl::StatusOr<std::unique_ptr<PlannerServer>> server = PlannerServer::Start(config);
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = *std::move(server);
  }

  // TLS channel credentials trusting `ca` ("ca.pem", "other_ca.pem" or "" for
  // the system's roots), with the client certificate `client` ("client",
  // "other_client" or "" for none).
  static std::shared_ptr<grpc::ChannelCredentials> Tls(const std::string& ca,
                                                       const std::string& client = "") {
    TlsClientFiles files;
    if (!ca.empty()) files.ca = certs_->Path(ca);
    if (!client.empty()) {
      files.cert = certs_->Path(client + ".pem");
      files.key = certs_->Path(client + ".key");
    }
    absl::StatusOr<std::shared_ptr<grpc::ChannelCredentials>> credentials =
        TlsChannelCredentialsFromFiles(files);
    EXPECT_TRUE(credentials.ok()) << credentials.status();
    return credentials.ok() ? *credentials : nullptr;
  }

  int port() const { return server_->port(); }

  double Metric(const std::string& series) const {
    absl::StatusOr<std::string> text = HttpGet(server_->metrics_port(), "/metrics");
    if (!text.ok()) return -1;
    return MetricValue(*text, series).value_or(0);
  }

  static TestCertificates* certs_;
  static std::string* make_error_;
  std::unique_ptr<PlannerServer> server_;
};

TestCertificates* SecurityTest::certs_ = nullptr;
std::string* SecurityTest::make_error_ = nullptr;

// ---- TLS ----

TEST_F(SecurityTest, TlsServesAClientThatTrustsTheCa) {
  ASSERT_NO_FATAL_FAILURE(Start(TlsConfig()));
  std::shared_ptr<grpc::Channel> channel = Channel(port(), Tls("ca.pem"));
  for (const auto& [rpc, status] :
       EveryRpc(v1::PlannerService::NewStub(channel).get(), {})) {
    EXPECT_TRUE(status.ok()) << rpc << ": " << StatusText(status);
  }
  HealthResponse::ServingStatus serving = HealthResponse::UNKNOWN;
  const grpc::Status health = HealthCheck(channel, "", &serving);
  ASSERT_TRUE(health.ok()) << StatusText(health);
  EXPECT_EQ(serving, HealthResponse::SERVING);

  // The same through PlannerClient, checking the certificate's DNS name.
  // (By address and tls_server_name rather than "localhost:PORT": c-ares,
  // gRPC's DNS resolver, leaks a few bytes per lookup under LeakSanitizer.)
  ClientOptions options;
  options.credentials = Tls("ca.pem");
  options.tls_server_name = "localhost";
  PlannerClient client(absl::StrCat("127.0.0.1:", port()), options);
  absl::StatusOr<v1::PlanPathResponse> response = client.PlanPath(EmptyRoomRequest());
  ASSERT_TRUE(response.ok()) << response.status();
  EXPECT_EQ(response->status(), v1::PLAN_STATUS_FOUND);
  options.tls_server_name = "other.example";
  PlannerClient misnamed(absl::StrCat("127.0.0.1:", port()), options);
  response = misnamed.PlanPath(EmptyRoomRequest());
  EXPECT_EQ(response.status().code(), absl::StatusCode::kUnavailable)
      << response.status();
}

TEST_F(SecurityTest, TlsRefusesAClientThatDoesNotTrustTheCa) {
  ASSERT_NO_FATAL_FAILURE(Start(TlsConfig()));
  {
    SCOPED_TRACE("a client trusting another CA");
    std::shared_ptr<grpc::Channel> channel = Channel(port(), Tls("other_ca.pem"));
    const grpc::Status s = PlanOn(channel);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAVAILABLE) << StatusText(s);
    HealthResponse::ServingStatus serving = HealthResponse::UNKNOWN;
    EXPECT_FALSE(HealthCheck(channel, "", &serving).ok());
  }
  {
    SCOPED_TRACE("a client trusting only the system's CAs");
    const grpc::Status s = PlanOn(Channel(port(), Tls("")));
    EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAVAILABLE) << StatusText(s);
  }
  {
    SCOPED_TRACE("a plaintext client");
    const grpc::Status s = PlanOn(Channel(port(), grpc::InsecureChannelCredentials()));
    EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAVAILABLE) << StatusText(s);
  }
  {
    SCOPED_TRACE("a name the certificate does not carry");
    const grpc::Status s = PlanOn(Channel(port(), Tls("ca.pem"), "other.example"));
    EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAVAILABLE) << StatusText(s);
  }
  // No refused client reached the Planner.
  EXPECT_EQ(Metric(R"(parapath_calls_total{method="PlanPath",code="OK"})"), 0.0);
  EXPECT_TRUE(PlanOn(Channel(port(), Tls("ca.pem"))).ok());
  EXPECT_EQ(Metric(R"(parapath_calls_total{method="PlanPath",code="OK"})"), 1.0);
}

// ---- Mutual TLS ----

TEST_F(SecurityTest, MutualTlsRefusesAClientWithoutACertificate) {
  ASSERT_NO_FATAL_FAILURE(Start(MutualTlsConfig()));
  std::shared_ptr<grpc::Channel> channel = Channel(port(), Tls("ca.pem"));
  const grpc::Status s = PlanOn(channel);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAVAILABLE) << StatusText(s);
  // Health is behind the same handshake.
  HealthResponse::ServingStatus serving = HealthResponse::UNKNOWN;
  EXPECT_FALSE(HealthCheck(channel, "", &serving).ok());
}

TEST_F(SecurityTest, MutualTlsRefusesACertificateFromAnotherCa) {
  ASSERT_NO_FATAL_FAILURE(Start(MutualTlsConfig()));
  const grpc::Status s = PlanOn(Channel(port(), Tls("ca.pem", "other_client")));
  EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAVAILABLE) << StatusText(s);
}

TEST_F(SecurityTest, MutualTlsServesAClientWithACertificate) {
  ASSERT_NO_FATAL_FAILURE(Start(MutualTlsConfig()));
  std::shared_ptr<grpc::Channel> channel = Channel(port(), Tls("ca.pem", "client"));
  for (const auto& [rpc, status] :
       EveryRpc(v1::PlannerService::NewStub(channel).get(), {})) {
    EXPECT_TRUE(status.ok()) << rpc << ": " << StatusText(status);
  }
  HealthResponse::ServingStatus serving = HealthResponse::UNKNOWN;
  const grpc::Status health =
      HealthCheck(channel, "parapath.v1.PlannerService", &serving);
  ASSERT_TRUE(health.ok()) << StatusText(health);
  EXPECT_EQ(serving, HealthResponse::SERVING);
}

// ---- Bearer tokens ----

TEST_F(SecurityTest, MissingOrBadTokenIsUnauthenticatedForEveryPlannerRpc) {
  ASSERT_NO_FATAL_FAILURE(Start(TokenConfig()));
  std::shared_ptr<grpc::Channel> channel =
      Channel(port(), grpc::InsecureChannelCredentials());
  auto stub = v1::PlannerService::NewStub(channel);
  const std::string token = kToken;
  const std::vector<std::pair<const char*, std::optional<std::string>>> bad = {
      {"no authorization metadata", std::nullopt},
      {"an empty header", ""},
      {"the bare token, no scheme", token},
      {"another scheme", "Basic " + token},
      {"Bearer and nothing", "Bearer "},
      {"a wrong token", "Bearer wrong-token-0123456789abcdef"},
      {"the token's first half", "Bearer " + token.substr(0, token.size() / 2)},
      {"the token with one more byte", "Bearer " + token + "0"},
      {"the token with its last byte changed",
       "Bearer " + token.substr(0, token.size() - 1) + "b"},
      {"the token file's comment line", "Bearer # accepted tokens"},
  };
  for (const auto& [name, authorization] : bad) {
    SCOPED_TRACE(name);
    for (const auto& [rpc, status] : EveryRpc(stub.get(), authorization)) {
      SCOPED_TRACE(rpc);
      EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAUTHENTICATED)
          << StatusText(status);
      EXPECT_TRUE(absl::StartsWith(status.error_message(), "authorization"))
          << status.error_message();
      // What the caller sent is never echoed.
      if (authorization.has_value() && authorization->size() > 8) {
        EXPECT_FALSE(absl::StrContains(status.error_message(), *authorization))
            << status.error_message();
      }
    }
  }
  // Refused calls took no place under --max-concurrent-calls and did no
  // work: every one was counted as UNAUTHENTICATED, none as anything else.
  EXPECT_TRUE(WaitFor([&] { return Metric("parapath_calls_in_flight") == 0.0; },
                      std::chrono::seconds(2)));
  EXPECT_EQ(Metric(R"(parapath_calls_total{method="PlanPath",code="UNAUTHENTICATED"})"),
            static_cast<double>(bad.size()));
  EXPECT_EQ(Metric(R"(parapath_calls_total{method="PlanPath",code="OK"})"), 0.0);
  EXPECT_EQ(Metric("parapath_scene_store_scenes{kind=\"2d\"}"), 0.0);
}

TEST_F(SecurityTest, GoodTokenIsServedAndHealthNeedsNone) {
  ASSERT_NO_FATAL_FAILURE(Start(TokenConfig()));
  std::shared_ptr<grpc::Channel> channel =
      Channel(port(), grpc::InsecureChannelCredentials());
  auto stub = v1::PlannerService::NewStub(channel);
  for (const std::string& authorization :
       {absl::StrCat("Bearer ", kToken), absl::StrCat("bearer ", kToken),
        absl::StrCat("Bearer ", kRotatedToken)}) {
    SCOPED_TRACE(authorization);
    for (const auto& [rpc, status] : EveryRpc(stub.get(), authorization)) {
      EXPECT_TRUE(status.ok()) << rpc << ": " << StatusText(status);
    }
  }
  for (const std::string service : {"", "parapath.v1.PlannerService"}) {
    SCOPED_TRACE("health of \"" + service + "\" without a token");
    HealthResponse::ServingStatus serving = HealthResponse::UNKNOWN;
    const grpc::Status health = HealthCheck(channel, service, &serving);
    ASSERT_TRUE(health.ok()) << StatusText(health);
    EXPECT_EQ(serving, HealthResponse::SERVING);
  }

  // PlannerClient sends ClientOptions::auth_token (read from a file as the
  // CLI does) on every call, the PutScene of a scene sent by id included.
  absl::StatusOr<std::string> token = ReadTokenFile(certs_->Path("tokens"));
  ASSERT_TRUE(token.ok()) << token.status();
  EXPECT_EQ(*token, kToken);
  ClientOptions options;
  options.auth_token = *token;
  PlannerClient client(absl::StrCat("127.0.0.1:", port()), options);
  absl::StatusOr<v1::PlanPathResponse> response = client.PlanPath(EmptyRoomRequest());
  ASSERT_TRUE(response.ok()) << response.status();
  EXPECT_EQ(response->status(), v1::PLAN_STATUS_FOUND);
  EXPECT_EQ(Metric("parapath_scene_store_scenes{kind=\"2d\"}"),
            1.0);  // Uploaded with the token.

  PlannerClient without(absl::StrCat("127.0.0.1:", port()), ClientOptions{});
  response = without.PlanPath(EmptyRoomRequest());
  EXPECT_EQ(response.status().code(), absl::StatusCode::kUnauthenticated)
      << response.status();
}

TEST_F(SecurityTest, TokenAndMutualTlsTogetherNeedBoth) {
  ASSERT_NO_FATAL_FAILURE(Start(TokenConfig(MutualTlsConfig())));
  std::shared_ptr<grpc::Channel> channel = Channel(port(), Tls("ca.pem", "client"));
  grpc::Status s = PlanOn(channel);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAUTHENTICATED) << StatusText(s);
  s = PlanOn(channel, absl::StrCat("Bearer ", kToken));
  EXPECT_TRUE(s.ok()) << StatusText(s);
  s = PlanOn(Channel(port(), Tls("ca.pem")), absl::StrCat("Bearer ", kToken));
  EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAVAILABLE) << StatusText(s);
}

// ---- Start-up errors ----

TEST_F(SecurityTest, StartRefusesBadFilesNamingTheFlag) {
  const std::string missing = certs_->Path("no-such-file.pem");
  const std::string garbage = certs_->Write("garbage.pem", "not a certificate\n");
  struct Case {
    const char* name;
    std::function<void(ServerConfig*)> spoil;
    const char* flag;  // The message starts with it.
  };
  const std::vector<Case> cases = {
      {"missing certificate file", [&](ServerConfig* c) { c->tls_cert_file = missing; },
       "--tls-cert"},
      {"certificate file is a folder",
       [&](ServerConfig* c) { c->tls_cert_file = certs_->dir(); }, "--tls-cert"},
      {"certificate file holds no certificate",
       [&](ServerConfig* c) { c->tls_cert_file = garbage; }, "--tls-cert"},
      {"missing key file", [&](ServerConfig* c) { c->tls_key_file = missing; },
       "--tls-key"},
      {"key file holds no key", [&](ServerConfig* c) { c->tls_key_file = garbage; },
       "--tls-key"},
      {"key of another certificate",
       [&](ServerConfig* c) { c->tls_key_file = certs_->Path("client.key"); },
       "--tls-key"},
      {"certificate without a key", [](ServerConfig* c) { c->tls_key_file.clear(); },
       "--tls-cert"},
      {"key without a certificate", [](ServerConfig* c) { c->tls_cert_file.clear(); },
       "--tls-key"},
      {"missing client CA file",
       [&](ServerConfig* c) { c->tls_client_ca_file = missing; }, "--tls-client-ca"},
      {"client CA file holds no certificate",
       [&](ServerConfig* c) { c->tls_client_ca_file = garbage; }, "--tls-client-ca"},
      {"client CA without TLS",
       [&](ServerConfig* c) {
         c->tls_cert_file.clear();
         c->tls_key_file.clear();
         c->tls_client_ca_file = certs_->Path("ca.pem");
       },
       "--tls-client-ca"},
      {"missing token file", [&](ServerConfig* c) { c->auth_token_file = missing; },
       "--auth-token-file"},
      {"token file holds no token",
       [&](ServerConfig* c) {
         c->auth_token_file = certs_->Write("empty-tokens", "# none yet\n\n");
       },
       "--auth-token-file"},
      {"token too short",
       [&](ServerConfig* c) { c->auth_token_file = certs_->Write("short", "abc\n"); },
       "--auth-token-file"},
      {"token with a space",
       [&](ServerConfig* c) {
         c->auth_token_file = certs_->Write("spaced", "abcdefgh ijklmnopqrst\n");
       },
       "--auth-token-file"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    ServerConfig config = TlsConfig();
    c.spoil(&config);
    absl::StatusOr<std::unique_ptr<PlannerServer>> server = PlannerServer::Start(config);
    ASSERT_FALSE(server.ok());
    EXPECT_EQ(server.status().code(), absl::StatusCode::kInvalidArgument)
        << server.status();
    EXPECT_TRUE(absl::StartsWith(server.status().message(), c.flag))
        << server.status().message();
  }
  // What the token file held is never echoed.
  ServerConfig config = Config();
  config.auth_token_file = certs_->Write("short-secret", "s3cr3t\n");
  absl::StatusOr<std::unique_ptr<PlannerServer>> server = PlannerServer::Start(config);
  ASSERT_FALSE(server.ok());
  EXPECT_FALSE(absl::StrContains(server.status().message(), "s3cr3t")) << server.status();
}

TEST_F(SecurityTest, ClientCredentialErrorsNameTheFlag) {
  const std::string missing = certs_->Path("no-such-file.pem");
  absl::StatusOr<std::shared_ptr<grpc::ChannelCredentials>> c =
      TlsChannelCredentialsFromFiles({missing, "", ""});
  EXPECT_TRUE(absl::StartsWith(c.status().message(), "--tls-ca")) << c.status();
  c = TlsChannelCredentialsFromFiles({"", certs_->Path("client.pem"), ""});
  EXPECT_TRUE(absl::StartsWith(c.status().message(), "--tls-cert")) << c.status();
  c = TlsChannelCredentialsFromFiles({"", certs_->Path("client.pem"), missing});
  EXPECT_TRUE(absl::StartsWith(c.status().message(), "--tls-key")) << c.status();
  absl::StatusOr<std::string> token = ReadTokenFile(missing);
  EXPECT_TRUE(absl::StartsWith(token.status().message(), "--auth-token-file"))
      << token.status();
  token = ReadTokenFile(certs_->Write("blank", "\n  \n# comment\n"));
  EXPECT_TRUE(absl::StartsWith(token.status().message(), "--auth-token-file"))
      << token.status();
}

}  // namespace
}  // namespace parapath
