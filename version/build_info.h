// What a binary was built from: the version of CMake's project(VERSION), the
// git commit of the source tree (read at build time; "unknown" outside a git
// checkout or without git, or as -DPARAPATH_GIT_COMMIT=... says) and the
// CMake build type. For every binary's --version and the server's
// parapath_build_info metric.
//
// Constants; thread-safe.

#ifndef PARAPATH_VERSION_BUILD_INFO_H_
#define PARAPATH_VERSION_BUILD_INFO_H_

#include <string>

#include "absl/strings/string_view.h"

namespace parapath {

struct BuildInfo {
  const char* version;     // "0.1.0"
  const char* commit;      // 12 hex digits, or "unknown"
  const char* build_type;  // "Release", "Debug", ...; "unknown" when none
};

[[nodiscard]] const BuildInfo& GetBuildInfo();

// "<program> <version> (commit <commit>, <build type> build)", the line
// that --version prints.
[[nodiscard]] std::string VersionLine(absl::string_view program);

}  // namespace parapath

#endif  // PARAPATH_VERSION_BUILD_INFO_H_
