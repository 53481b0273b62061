// Bearer-token authentication of Planner calls (--auth-token-file).
//
// A call is let in when its `authorization` metadata is "Bearer <token>" (the
// scheme in any case, RFC 6750) for one of the accepted tokens; a missing
// header, another scheme or a wrong token is UNAUTHENTICATED, with a message
// that never repeats what the caller sent. Tokens are compared as SHA-256
// digests with CRYPTO_memcmp: the time taken depends neither on where a wrong
// token first differs nor on its length.
//
// Only parapath.v1.PlannerService calls are checked (server/planner_service.cc);
// grpc.health.v1 and reflection stay open (docs/security.md says why).
//
// A BearerTokens is immutable after construction: const methods may be called
// from any number of threads at once.

#ifndef PARAPATH_SERVER_AUTH_H_
#define PARAPATH_SERVER_AUTH_H_

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace parapath {

class BearerTokens {
 public:
  // The tokens of a token file: one a line, surrounding whitespace ignored,
  // blank lines and lines starting with '#' skipped (several lines let a
  // token be rotated without a window where no token works). A file that
  // cannot be read or holds no token is INVALID_ARGUMENT naming
  // --auth-token-file and the path; so is a token with a space or a control
  // character in it, or one shorter than kMinTokenBytes.
  [[nodiscard]] static absl::StatusOr<BearerTokens> FromFile(const std::string& path);

  // The same from the tokens themselves (same rules); `source` names them in
  // messages.
  [[nodiscard]] static absl::StatusOr<BearerTokens> FromText(absl::string_view text,
                                                             absl::string_view source);

  // OK when `authorization` (the value of the call's `authorization` metadata;
  // nullptr when absent) carries an accepted token; else UNAUTHENTICATED.
  [[nodiscard]] absl::Status Check(const std::string* authorization) const;

  [[nodiscard]] size_t size() const { return digests_.size(); }

  // Shorter tokens are refused at start-up: a bearer token is a secret, and
  // 16 bytes (e.g. `openssl rand -hex 16` gives 32) is a floor, not a target.
  static constexpr size_t kMinTokenBytes = 16;

 private:
  using Digest = std::array<uint8_t, 32>;
  explicit BearerTokens(std::vector<Digest> digests) : digests_(std::move(digests)) {}
  [[nodiscard]] static Digest Sha256(absl::string_view bytes);

  std::vector<Digest> digests_;
};

}  // namespace parapath

#endif  // PARAPATH_SERVER_AUTH_H_
