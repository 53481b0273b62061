// Whole-file reads for the importers, with status errors naming the file.
//
// Internal to core/io. Thread-safe.

#ifndef PARAPATH_CORE_IO_FILE_BYTES_H_
#define PARAPATH_CORE_IO_FILE_BYTES_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace parapath {

// The bytes of the file at `path`. NOT_FOUND when it does not exist,
// INVALID_ARGUMENT for a directory or a read error. Messages start with
// `label` (e.g. "office.yaml: image office.pgm").
[[nodiscard]] absl::StatusOr<std::string> ReadFileBytes(const std::string& path,
                                                        absl::string_view label);

}  // namespace parapath

#endif  // PARAPATH_CORE_IO_FILE_BYTES_H_
