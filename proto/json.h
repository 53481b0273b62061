// Protobuf JSON files and strings for the parapath.v1 messages (the protobuf
// JSON mapping, docs/design.md section 3).
//
// Reading accepts both the proto field names ("theta_slices") and the JSON
// names ("thetaSlices"), and refuses unknown fields so that a typo is
// reported, with the file's name. It also reads the files of v1's first
// draft, which older tools and shared data still write:
//   - enum values without their type's prefix ("SHORTEST" for
//     OBJECTIVE_SHORTEST, "FOUND" for PLAN_STATUS_FOUND);
//   - the flat 3D options: fields of PlanOptions (theta_slices, objective,
//     ...) written straight into a PlanOptions3 are read into its `plan`.
// Writing uses the proto field names and the current enum value names, and
// prints every primitive field, defaults included.
//
// Every error is a status whose message starts with the source's name (the
// file path, or the `source` argument): INVALID_ARGUMENT for text that is not
// the message, RESOURCE_EXHAUSTED for a file over the size limit, NOT_FOUND or
// UNAVAILABLE when the file cannot be read.
//
// Pure functions (apart from reading the file); thread-safe.

#ifndef PARAPATH_PROTO_JSON_H_
#define PARAPATH_PROTO_JSON_H_

#include <cstddef>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "google/protobuf/descriptor.h"
#include "google/protobuf/message.h"

namespace parapath {

// Largest JSON file ReadJsonFile accepts.
inline constexpr size_t kMaxJsonFileBytes = size_t{512} << 20;

enum class JsonStyle {
  kCompact,  // One line, no spaces: one message a line (batch output).
  kPretty,   // Indented, one field a line.
};

// Parses `json` into `message` (cleared first). `source` names the text in
// messages, e.g. a file path.
// REQUIRES: message != nullptr.
[[nodiscard]] absl::Status ParseJson(absl::string_view json, absl::string_view source,
                                     google::protobuf::Message* message);

// Reads the file at `path` (a regular file or a pipe) and parses it into
// `message` (cleared first). An empty file or a directory is INVALID_ARGUMENT.
// REQUIRES: message != nullptr.
[[nodiscard]] absl::Status ReadJsonFile(const std::string& path,
                                        google::protobuf::Message* message,
                                        size_t max_bytes = kMaxJsonFileBytes);

// The value of `type` called `name`: its own name ("OBJECTIVE_SHORTEST"), or
// the draft's name without the type's prefix ("SHORTEST"; the prefix is the
// type's name in upper snake case, "OBJECTIVE_"). nullptr when neither
// names a value.
[[nodiscard]] const google::protobuf::EnumValueDescriptor* FindEnumValue(
    const google::protobuf::EnumDescriptor& type, absl::string_view name);

// The message as JSON, without a trailing newline.
[[nodiscard]] absl::StatusOr<std::string> ToJson(const google::protobuf::Message& message,
                                                 JsonStyle style);

}  // namespace parapath

#endif  // PARAPATH_PROTO_JSON_H_
