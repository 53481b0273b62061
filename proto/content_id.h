// Content-addressed ids of stored scenes: the same scene gets the same id on
// every replica, so a client may send the id to any of them.

#ifndef PARAPATH_PROTO_CONTENT_ID_H_
#define PARAPATH_PROTO_CONTENT_ID_H_

#include <string>

#include "absl/strings/string_view.h"
#include "google/protobuf/message_lite.h"

namespace parapath {

// "sha256:" and the 64 hex digits of SHA-256 over `salt` followed by the
// message's deterministic binary serialization.
[[nodiscard]] std::string ContentId(absl::string_view salt,
                                    const google::protobuf::MessageLite& message);

}  // namespace parapath

#endif  // PARAPATH_PROTO_CONTENT_ID_H_
