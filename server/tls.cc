#include "server/tls.h"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>

#include <string>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "core/status_macros.h"
#include "grpcpp/security/server_credentials.h"
#include "server/read_file.h"

namespace parapath {
namespace {

// How many PEM certificates `pem` holds (0 when none parses).
int CountCertificates(const std::string& pem) {
  BIO* bio = BIO_new_mem_buf(pem.data(), static_cast<int>(pem.size()));
  if (bio == nullptr) return 0;
  int count = 0;
  while (X509* cert = PEM_read_bio_X509(bio, nullptr, nullptr, nullptr)) {
    X509_free(cert);
    ++count;
  }
  BIO_free(bio);
  ERR_clear_error();  // The read past the last certificate leaves an error.
  return count;
}

// Whether the private key in `key_pem` belongs to the first certificate of
// `cert_pem`; an error naming --tls-key when the key does not parse.
absl::Status CheckKeyMatches(const std::string& cert_pem, const std::string& key_pem,
                             const TlsFiles& files) {
  BIO* key_bio = BIO_new_mem_buf(key_pem.data(), static_cast<int>(key_pem.size()));
  EVP_PKEY* key = key_bio != nullptr
                      ? PEM_read_bio_PrivateKey(key_bio, nullptr, nullptr, nullptr)
                      : nullptr;
  BIO_free(key_bio);
  if (key == nullptr) {
    ERR_clear_error();
    return absl::InvalidArgumentError(absl::StrCat(
        "--tls-key ", files.key, ": holds no PEM private key (or it is encrypted)"));
  }
  BIO* cert_bio = BIO_new_mem_buf(cert_pem.data(), static_cast<int>(cert_pem.size()));
  X509* cert = cert_bio != nullptr
                   ? PEM_read_bio_X509(cert_bio, nullptr, nullptr, nullptr)
                   : nullptr;
  BIO_free(cert_bio);
  const bool matches = cert != nullptr && X509_check_private_key(cert, key) == 1;
  X509_free(cert);
  EVP_PKEY_free(key);
  ERR_clear_error();
  if (!matches) {
    return absl::InvalidArgumentError(absl::StrCat("--tls-key ", files.key,
                                                   ": does not match the certificate of "
                                                   "--tls-cert ",
                                                   files.cert));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> ServerCredentialsFromFiles(
    const TlsFiles& files) {
  if (files.cert.empty() && files.key.empty() && files.client_ca.empty()) {
    return grpc::InsecureServerCredentials();
  }
  if (files.cert.empty()) {
    return absl::InvalidArgumentError(
        files.key.empty() ? "--tls-client-ca needs --tls-cert and --tls-key (mutual TLS "
                            "is TLS with client certificates)"
                          : "--tls-key needs --tls-cert");
  }
  if (files.key.empty()) return absl::InvalidArgumentError("--tls-cert needs --tls-key");

  ASSIGN_OR_RETURN(std::string cert, ReadFlagFile("--tls-cert", files.cert));
  if (CountCertificates(cert) == 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("--tls-cert ", files.cert, ": holds no PEM certificate"));
  }
  ASSIGN_OR_RETURN(std::string key, ReadFlagFile("--tls-key", files.key));
  RETURN_IF_ERROR(CheckKeyMatches(cert, key, files));

  grpc::SslServerCredentialsOptions options(GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE);
  options.pem_key_cert_pairs.push_back({key, cert});
  if (!files.client_ca.empty()) {
    ASSIGN_OR_RETURN(std::string ca, ReadFlagFile("--tls-client-ca", files.client_ca));
    if (CountCertificates(ca) == 0) {
      return absl::InvalidArgumentError(absl::StrCat("--tls-client-ca ", files.client_ca,
                                                     ": holds no PEM certificate"));
    }
    options.pem_root_certs = ca;
    options.client_certificate_request =
        GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY;
  }
  return grpc::SslServerCredentials(options);
}

}  // namespace parapath
