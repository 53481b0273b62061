// Reading the small files named on parapath_server's command line (TLS
// certificates and keys, the token file), with errors that name the flag.
//
// Pure function; thread-safe.

#ifndef PARAPATH_SERVER_READ_FILE_H_
#define PARAPATH_SERVER_READ_FILE_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace parapath {

// The whole of the file at `path`, at most 1 MiB. An empty path, a file that
// cannot be opened or read (with the system's reason), a directory, or a file
// over 1 MiB is INVALID_ARGUMENT "<flag> <path>: ...".
[[nodiscard]] absl::StatusOr<std::string> ReadFlagFile(absl::string_view flag,
                                                       const std::string& path);

}  // namespace parapath

#endif  // PARAPATH_SERVER_READ_FILE_H_
