// parapath_health_probe: one grpc.health.v1.Health/Check call, for container
// health checks (docker/Dockerfile's HEALTHCHECK, compose's depends_on
// condition) where no other gRPC client is in the image.
//
//   parapath_health_probe [--addr HOST:PORT] [--service NAME] [--timeout-ms N]
//                         [--tls-ca PEM [--tls-cert PEM --tls-key PEM]]
//                         [--tls-server-name NAME]
//
// With --tls-ca (or --tls-cert, or --tls-server-name) it connects over TLS,
// presenting the client certificate to a server that asks for one (mutual
// TLS). Health needs no bearer token, so there is no token flag.
// --version prints the version, git commit and build type.
// Exit 0 when the server answers SERVING; 1 otherwise (NOT_SERVING while it
// drains, UNKNOWN, or the call failed), with the reason on stderr. Kubernetes
// needs no such program: its probes speak grpc.health.v1 themselves.

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <string>
#include <tuple>

#include "CLI/CLI.hpp"
#include "grpc/health/v1/health.grpc.pb.h"
#include "grpc/health/v1/health.pb.h"
#include "grpcpp/client_context.h"
#include "grpcpp/create_channel.h"
#include "grpcpp/security/credentials.h"
#include "version/build_info.h"

int main(int argc, char** argv) {
  std::string address = "127.0.0.1:50051";
  std::string service;
  int timeout_ms = 2000;
  CLI::App app{"parapath_health_probe: exit 0 when a gRPC server's health is SERVING"};
  app.set_version_flag("--version", parapath::VersionLine("parapath_health_probe"),
                       "Print the version, git commit and build type, and exit");
  app.add_option("--addr", address, "Server address HOST:PORT")->capture_default_str();
  app.add_option("--service", service, "Service to check (empty: the whole server)");
  app.add_option("--timeout-ms", timeout_ms, "Deadline of the call")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  std::string ca_file;
  std::string cert_file;
  std::string key_file;
  std::string server_name;
  app.add_option("--tls-ca", ca_file, "Connect with TLS, trusting these PEM CAs");
  CLI::Option* cert_flag =
      app.add_option("--tls-cert", cert_file, "Client certificate (PEM), mutual TLS");
  CLI::Option* key_flag =
      app.add_option("--tls-key", key_file, "Key (PEM) of --tls-cert");
  cert_flag->needs(key_flag);
  key_flag->needs(cert_flag);
  app.add_option("--tls-server-name", server_name,
                 "Name the server's certificate must carry, when not the host of --addr");
  CLI11_PARSE(app, argc, argv);

  std::shared_ptr<grpc::ChannelCredentials> credentials =
      grpc::InsecureChannelCredentials();
  grpc::ChannelArguments args;
  if (!ca_file.empty() || !cert_file.empty() || !server_name.empty()) {
    grpc::SslCredentialsOptions tls;
    for (auto [flag, path, pem] :
         {std::tuple{"--tls-ca", &ca_file, &tls.pem_root_certs},
          std::tuple{"--tls-cert", &cert_file, &tls.pem_cert_chain},
          std::tuple{"--tls-key", &key_file, &tls.pem_private_key}}) {
      if (path->empty()) continue;
      std::ifstream in(*path, std::ios::binary);
      if (!in) {
        std::cerr << "parapath_health_probe: " << flag << " " << *path
                  << ": cannot read: " << std::strerror(errno) << "\n";
        return 1;
      }
      pem->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    credentials = grpc::SslCredentials(tls);
    if (!server_name.empty()) args.SetSslTargetNameOverride(server_name);
  }
  auto stub = grpc::health::v1::Health::NewStub(
      grpc::CreateCustomChannel(address, credentials, args));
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
