// The gRPC server credentials of parapath_server: plaintext, TLS
// (--tls-cert, --tls-key) or mutual TLS (--tls-client-ca as well: every client
// must present a certificate that chains to that CA).
//
// The files are read and parsed here, before gRPC sees them, so that a bad
// file stops the start-up with a message naming its flag instead of a failed
// listen: a file that cannot be read, PEM that holds no certificate or key, a
// key that does not belong to the certificate, a client CA or key without a
// certificate.
//
// Pure function; thread-safe.

#ifndef PARAPATH_SERVER_TLS_H_
#define PARAPATH_SERVER_TLS_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "grpcpp/security/server_credentials.h"

namespace parapath {

struct TlsFiles {
  std::string cert;  // PEM certificate chain, leaf first; empty: plaintext.
  std::string key;   // PEM private key of the leaf.
  // PEM CA certificates that client certificates must chain to; empty: no
  // client certificate is asked for.
  std::string client_ca;
};

// Plaintext credentials when files.cert, files.key and files.client_ca are all
// empty; TLS when cert and key are set; mutual TLS with client_ca too.
// Anything else, or a bad file, is INVALID_ARGUMENT naming the flag
// ("--tls-key /etc/parapath/key.pem: does not match --tls-cert ...").
[[nodiscard]] absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>>
ServerCredentialsFromFiles(const TlsFiles& files);

}  // namespace parapath

#endif  // PARAPATH_SERVER_TLS_H_
