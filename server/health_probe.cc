// parapath_health_probe: one grpc.health.v1.Health/Check call, for container
// health checks (docker/Dockerfile's HEALTHCHECK, compose's depends_on
// condition) where no other gRPC client is in the image.
//
//   parapath_health_probe [--addr HOST:PORT] [--service NAME] [--timeout-ms N]
//
// Exit 0 when the server answers SERVING; 1 otherwise (NOT_SERVING while it
// drains, UNKNOWN, or the call failed), with the reason on stderr. Kubernetes
// needs no such program: its probes speak grpc.health.v1 themselves.

#include <chrono>
#include <iostream>
#include <string>

#include "CLI/CLI.hpp"
#include "grpc/health/v1/health.grpc.pb.h"
#include "grpc/health/v1/health.pb.h"
#include "grpcpp/client_context.h"
#include "grpcpp/create_channel.h"
#include "grpcpp/security/credentials.h"

int main(int argc, char** argv) {
  std::string address = "127.0.0.1:50051";
  std::string service;
  int timeout_ms = 2000;
  CLI::App app{"parapath_health_probe: exit 0 when a gRPC server's health is SERVING"};
  app.add_option("--addr", address, "Server address HOST:PORT")->capture_default_str();
  app.add_option("--service", service, "Service to check (empty: the whole server)");
  app.add_option("--timeout-ms", timeout_ms, "Deadline of the call")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  auto stub = grpc::health::v1::Health::NewStub(
      grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() +
                       std::chrono::milliseconds(timeout_ms));
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(service);
  grpc::health::v1::HealthCheckResponse response;
  const grpc::Status status = stub->Check(&context, request, &response);
  if (!status.ok()) {
    std::cerr << "parapath_health_probe: " << address << ": code " << status.error_code()
              << ": " << status.error_message() << "\n";
    return 1;
  }
  const std::string name =
      grpc::health::v1::HealthCheckResponse::ServingStatus_Name(response.status());
  std::cout << name << "\n";
  return response.status() == grpc::health::v1::HealthCheckResponse::SERVING ? 0 : 1;
}
