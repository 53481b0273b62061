#include "server/auth.h"

#include <openssl/crypto.h>
#include <openssl/sha.h>

#include <utility>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "core/status_macros.h"
#include "server/read_file.h"

namespace parapath {
namespace {

constexpr char kFlag[] = "--auth-token-file";
constexpr absl::string_view kScheme = "bearer ";

}  // namespace

BearerTokens::Digest BearerTokens::Sha256(absl::string_view bytes) {
  Digest digest;
  SHA256(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(),
         digest.data());
  return digest;
}

absl::StatusOr<BearerTokens> BearerTokens::FromFile(const std::string& path) {
  ASSIGN_OR_RETURN(std::string text, ReadFlagFile(kFlag, path));
  return FromText(text, absl::StrCat(kFlag, " ", path));
}

absl::StatusOr<BearerTokens> BearerTokens::FromText(absl::string_view text,
                                                    absl::string_view source) {
  std::vector<Digest> digests;
  int line_number = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++line_number;
    const absl::string_view token = absl::StripAsciiWhitespace(line);
    if (token.empty() || token.front() == '#') continue;
    for (const char c : token) {
      if (c <= ' ' || c == 0x7f) {
        return absl::InvalidArgumentError(
            absl::StrCat(source, ": line ", line_number,
                         ": a token may not hold spaces or control characters"));
      }
    }
    if (token.size() < kMinTokenBytes) {
      // The token itself is never echoed.
      return absl::InvalidArgumentError(
          absl::StrCat(source, ": line ", line_number, ": the token has ", token.size(),
                       " bytes, fewer than ", kMinTokenBytes));
    }
    digests.push_back(Sha256(token));
  }
  if (digests.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": holds no token"));
  }
  return BearerTokens(std::move(digests));
}

absl::Status BearerTokens::Check(const std::string* authorization) const {
  if (authorization == nullptr) {
    return absl::UnauthenticatedError(
        "authorization: missing; this server requires \"authorization: Bearer <token>\" "
        "metadata");
  }
  const absl::string_view value = *authorization;
  if (value.size() < kScheme.size() ||
      !absl::EqualsIgnoreCase(value.substr(0, kScheme.size()), kScheme)) {
    return absl::UnauthenticatedError(
        "authorization: not a bearer token (expected \"Bearer <token>\")");
  }
  const Digest presented =
      Sha256(absl::StripAsciiWhitespace(value.substr(kScheme.size())));
  // Every accepted digest is compared, so the time does not say which one
  // (if any) matched.
  bool accepted = false;
  for (const Digest& digest : digests_) {
    accepted |= CRYPTO_memcmp(presented.data(), digest.data(), digest.size()) == 0;
  }
  if (!accepted) return absl::UnauthenticatedError("authorization: token not accepted");
  return absl::OkStatus();
}

}  // namespace parapath
