// Client-side security settings from files, as the `parapath` CLI's flags
// name them: TLS channel credentials (--tls-ca, and --tls-cert with --tls-key
// for mutual TLS) and a bearer token (--auth-token-file). PlannerClient takes
// the results in ClientOptions::credentials and ClientOptions::auth_token.
//
// Pure functions; thread-safe.

#ifndef PARAPATH_CLIENT_CREDENTIALS_H_
#define PARAPATH_CLIENT_CREDENTIALS_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "grpcpp/security/credentials.h"

namespace parapath {

struct TlsClientFiles {
  std::string ca;    // PEM CA certificates to trust; empty: the system's roots.
  std::string cert;  // PEM client certificate chain (mutual TLS); empty: none.
  std::string key;   // PEM private key of cert.
};

// TLS channel credentials from the files. A file that cannot be read, or a
// cert without a key (or the reverse), is INVALID_ARGUMENT naming the flag
// ("--tls-ca /x/ca.pem: cannot read: No such file or directory").
[[nodiscard]] absl::StatusOr<std::shared_ptr<grpc::ChannelCredentials>>
TlsChannelCredentialsFromFiles(const TlsClientFiles& files);

// The bearer token of a token file: its first line that is neither blank nor
// a '#' comment, without surrounding whitespace (a server's token file, with
// several tokens, works too). INVALID_ARGUMENT naming --auth-token-file when
// the file cannot be read or holds no token.
[[nodiscard]] absl::StatusOr<std::string> ReadTokenFile(const std::string& path);

}  // namespace parapath

#endif  // PARAPATH_CLIENT_CREDENTIALS_H_
