// How the map import names a field below a caller's prefix in its messages.
//
// Internal to core/map and core/io. Pure function; thread-safe.

#ifndef PARAPATH_CORE_MAP_FIELD_PATH_H_
#define PARAPATH_CORE_MAP_FIELD_PATH_H_

#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"

namespace parapath {

// `name` below `prefix`: a field path prefix ending in '.' ("grid.") is
// followed directly ("grid.cells"), a file name or other label ("office.yaml")
// by ": " ("office.yaml: resolution"), and an empty prefix gives `name`.
[[nodiscard]] inline std::string FieldPath(absl::string_view prefix,
                                           absl::string_view name) {
  if (prefix.empty()) return std::string(name);
  if (prefix.back() == '.') return absl::StrCat(prefix, name);
  return absl::StrCat(prefix, ": ", name);
}

}  // namespace parapath

#endif  // PARAPATH_CORE_MAP_FIELD_PATH_H_
